# MCAP recorder (fishtail-twin record / node recorder). Output is a rosbag2-style directory.
/fishtail/recorder:
  ros__parameters:
    chunk_size_bytes: 786432    # rosbag2's MCAP default (768 KiB); a SIGKILL loses at most one
    compression: zstd           # zstd | lz4 | none (per chunk)
    max_bag_size_bytes: 0       # split to NAME_1.mcap, ... past this size; 0 = never
    max_bag_duration_s: 0.0     # split past this log-time span; 0 = never
    time_source: sim            # sim: message header stamp / sim clock; receive: wall clock
    discovery_period_s: 0.5     # graph scan for topics that appear later
    queue_depth: 1000           # subscription history depth (keep last)
