# Foxglove WebSocket bridge (fishtail-twin node foxglove; launch / replay --foxglove).
# The bridge serves the Foxglove WebSocket protocol (foxglove-sdk) on host:port. It binds
# to the loopback interface only: anyone who can reach the port sees every topic, with no
# authentication and no encryption. Set host to 0.0.0.0 (or one interface's address) only
# on a network you trust; see the README.
/fishtail/foxglove:
  ros__parameters:
    host: 127.0.0.1
    port: 8765                 # 0 = any free port (the bridge prints the one it got)
    # Per-client queue of the SDK's server, messages: when a client reads slower than the
    # twin publishes, the oldest queued messages are dropped (~1 s of every topic here).
    message_backlog_size: 1024
    # How often the bridge sends its sim time to the clients (Time capability), wall s.
    time_period_s: 0.05
