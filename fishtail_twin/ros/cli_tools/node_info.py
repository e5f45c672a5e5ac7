"""``fishtail-twin node list|info NODE``: ``ros2 node list`` / ``ros2 node info`` output.

``list``: the full names of the nodes on the domain, sorted (``-a``: hidden ones too;
``-c``: their count). ``info``: the node's subscribers, publishers, service servers and
clients, action servers and clients, each ``name: type``, hidden names left out unless
``--include-hidden``.
"""

from __future__ import annotations

from fishtail_twin.ros.cli_tools.graph import GraphSession

__all__ = ["node_list", "node_info"]


def node_list(s: GraphSession, all_nodes: bool = False, count: bool = False) -> list[str]:
    """Print the nodes, as ``ros2 node list``; returns them."""
    names = s.nodes(hidden=all_nodes)
    if count:
        print(len(names))
    elif names:
        print(*names, sep="\n")
    return names


def _hidden(name: str) -> bool:
    return any(part.startswith("_") for part in name.split("/"))


def node_info(s: GraphSession, node: str, include_hidden: bool = False) -> None:
    """Print a node's endpoints, as ``ros2 node info``."""
    from rclpy.action import graph as action_graph

    full = s.node_name(node)
    ns, name = full.rsplit("/", 1)
    ns = ns or "/"
    n = s.node
    sections = [
        ("Subscribers", n.get_subscriber_names_and_types_by_node(name, ns)),
        ("Publishers", n.get_publisher_names_and_types_by_node(name, ns)),
        ("Service Servers", n.get_service_names_and_types_by_node(name, ns)),
        ("Service Clients", n.get_client_names_and_types_by_node(name, ns)),
        ("Action Servers", action_graph.get_action_server_names_and_types_by_node(n, name, ns)),
        ("Action Clients", action_graph.get_action_client_names_and_types_by_node(n, name, ns)),
    ]
    print(full)
    for title, entries in sections:
        print(f"  {title}:")
        lines = [
            f"    {topic}: {', '.join(types)}"
            for topic, types in entries
            if include_hidden or not _hidden(topic)
        ]
        print(*lines, sep="\n")
