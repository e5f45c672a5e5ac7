"""The 3D scene in Foxglove's own schemas, built from the twin's ROS messages (pure).

The bridge derives the scene from two topics the twin already publishes, not from the
water model, so a replayed bag shows the same scene as the live twin:

* ``hydro/markers`` (``visualization_msgs/MarkerArray``) -> one ``foxglove.SceneUpdate``:
  each marker becomes one ``SceneEntity`` (id ``ns:id``, the marker's frame and stamp) with
  a ``LinePrimitive`` (LINE_LIST, LINE_STRIP: the tail's centre line) or a
  ``TriangleListPrimitive`` (TRIANGLE_LIST: body panels coloured by Cp, wake panels by the
  doublet strength; the hydro node chooses the colours, see
  :mod:`fishtail_twin.ros.hydro_node`); DELETE and DELETEALL become deletions. Other
  marker types are skipped (the twin publishes none) and reported.
* ``joint_states`` (``sensor_msgs/JointState``) -> ``foxglove.FrameTransforms`` along the
  URDF's tree (:mod:`fishtail_twin.ros.description.frames`): ``fish_body -> link_1 -> ...
  -> link_N`` by the joint angles, and the fixed ``link_N -> fin``, as
  ``robot_state_publisher`` would put them on ``/tf``; with the URDF on
  ``/robot_description`` a viewer poses the tail's links.
* ``odom`` (``nav_msgs/Odometry``, free swimming) -> ``foxglove.FrameTransforms``
  ``world`` -> ``fish_body``: the fish's pose, so that a 3D panel whose display frame is
  ``world`` follows the swimming fish (everything else is drawn in ``fish_body``).

Nothing here touches a ROS graph: the functions take deserialized messages and return
``foxglove.messages`` objects, so tests call them directly.
"""

from __future__ import annotations

from typing import Any

from foxglove.messages import (
    Color,
    Duration,
    FrameTransform,
    FrameTransforms,
    LinePrimitive,
    LinePrimitiveLineType,
    Point3,
    Pose,
    Quaternion,
    SceneEntity,
    SceneEntityDeletion,
    SceneEntityDeletionType,
    SceneUpdate,
    Timestamp,
    TriangleListPrimitive,
    Vector3,
)

__all__ = ["entity_id", "link_frame", "scene_update", "frame_transforms", "odometry_transforms"]

# visualization_msgs/msg/Marker constants (type and action)
_LINE_STRIP, _LINE_LIST, _TRIANGLE_LIST = 4, 5, 11
_DELETE, _DELETEALL = 2, 3
_LINE_TYPES = {
    _LINE_STRIP: LinePrimitiveLineType.LineStrip,
    _LINE_LIST: LinePrimitiveLineType.LineList,
}


def entity_id(marker: Any) -> str:
    """The SceneEntity id of a marker: ``ns:id``."""
    return f"{marker.ns}:{marker.id}"


def link_frame(i: int) -> str:
    """Frame id of link ``i`` (0-based): ``link_1`` .. ``link_N``."""
    return f"link_{i + 1}"


def _stamp(stamp: Any) -> Timestamp:
    return Timestamp(sec=int(stamp.sec), nsec=int(stamp.nanosec))


def _pose(pose: Any) -> Pose:
    p, q = pose.position, pose.orientation
    return Pose(
        position=Vector3(x=p.x, y=p.y, z=p.z),
        orientation=Quaternion(x=q.x, y=q.y, z=q.z, w=q.w),
    )


def _color(c: Any) -> Color:
    return Color(r=c.r, g=c.g, b=c.b, a=c.a)


def _primitive(marker: Any) -> dict[str, list[Any]] | None:
    """``{"lines": [...]}`` or ``{"triangles": [...]}`` for a marker, None if unsupported."""
    points = [Point3(x=p.x, y=p.y, z=p.z) for p in marker.points]
    colors = [_color(c) for c in marker.colors] if len(marker.colors) == len(points) else None
    pose, color = _pose(marker.pose), _color(marker.color)
    if marker.type in _LINE_TYPES:
        line = LinePrimitive(
            type=_LINE_TYPES[marker.type],
            thickness=float(marker.scale.x),
            pose=pose,
            points=points,
            color=color,
            colors=colors,
        )
        return {"lines": [line]}
    if marker.type == _TRIANGLE_LIST:
        tri = TriangleListPrimitive(pose=pose, points=points, color=color, colors=colors)
        return {"triangles": [tri]}
    return None


def scene_update(markers: Any) -> tuple[SceneUpdate, list[int]]:
    """A ``foxglove.SceneUpdate`` from a ``visualization_msgs/MarkerArray``.

    Returns:
        The update and the marker types that were skipped (unsupported), one per marker.
    """
    entities: list[SceneEntity] = []
    deletions: list[SceneEntityDeletion] = []
    skipped: list[int] = []
    for m in markers.markers:
        ts = _stamp(m.header.stamp)
        if m.action == _DELETEALL:
            deletions.append(SceneEntityDeletion(timestamp=ts, type=SceneEntityDeletionType.All))
            continue
        if m.action == _DELETE:
            deletions.append(
                SceneEntityDeletion(
                    timestamp=ts, type=SceneEntityDeletionType.MatchingId, id=entity_id(m)
                )
            )
            continue
        prim = _primitive(m)
        if prim is None:
            skipped.append(int(m.type))
            continue
        life = m.lifetime
        entities.append(
            SceneEntity(
                timestamp=ts,
                frame_id=m.header.frame_id,
                id=entity_id(m),
                lifetime=Duration(sec=int(life.sec), nsec=int(life.nanosec)),
                frame_locked=bool(m.frame_locked),
                **prim,
            )
        )
    return SceneUpdate(deletions=deletions, entities=entities), skipped


def frame_transforms(transforms: list[Any]) -> FrameTransforms:
    """``foxglove.FrameTransforms`` from the URDF tree's transforms
    (:class:`fishtail_twin.ros.description.tfmsg.Transform`, e.g. of a joint state)."""
    out = []
    for t in transforms:
        sec, nsec = divmod(int(t.stamp_ns), 1_000_000_000)
        x, y, z = t.translation
        qx, qy, qz, qw = t.rotation
        out.append(
            FrameTransform(
                timestamp=Timestamp(sec=sec, nsec=nsec),
                parent_frame_id=t.parent,
                child_frame_id=t.child,
                translation=Vector3(x=x, y=y, z=z),
                rotation=Quaternion(x=qx, y=qy, z=qz, w=qw),
            )
        )
    return FrameTransforms(transforms=out)


def odometry_transforms(odom: Any) -> FrameTransforms:
    """``foxglove.FrameTransforms`` ``header.frame_id`` -> ``child_frame_id`` (world ->
    fish_body) from a ``nav_msgs/Odometry``."""
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    return FrameTransforms(
        transforms=[
            FrameTransform(
                timestamp=_stamp(odom.header.stamp),
                parent_frame_id=odom.header.frame_id,
                child_frame_id=odom.child_frame_id,
                translation=Vector3(x=p.x, y=p.y, z=p.z),
                rotation=Quaternion(x=q.x, y=q.y, z=q.z, w=q.w),
            )
        ]
    )
