"""The tail's URDF, its frames and the TFMessage CDR, checked with outside tools:
urdf-parser-py parses the URDF, rosbags encodes and decodes the CDR (no ROS processes)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore
from urdf_parser_py.urdf import URDF

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.core.chain import Chain
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.convert import joint_names
from fishtail_twin.ros.description import frames, tfmsg
from fishtail_twin.ros.description.urdf import tail_inertias, tail_urdf

CFG = load_config()
TS = get_typestore(Stores.ROS2_JAZZY)


def _parse(cfg=CFG):
    return URDF.from_xml_string(tail_urdf(cfg))


def test_urdf_parses_with_one_revolute_joint_per_joint_state_name():
    robot = _parse()
    revolute = [j for j in robot.joints if j.type == "revolute"]
    assert [j.name for j in revolute] == joint_names(CFG.robot.n_links)
    assert robot.get_root() == "fish_body"
    chain = robot.get_chain("fish_body", "fin", joints=False)
    assert chain == ["fish_body", "link_1", "link_2", "link_3", "link_4", "fin"]
    for i, j in enumerate(revolute):
        assert j.axis == [0.0, 0.0, 1.0]
        assert j.dynamics.damping == CFG.chain.damping_nms_per_rad[i]
        assert j.limit.lower == -math.pi and j.limit.upper == math.pi
        # effort: the pressure torque at the rated pressure (order-1 polynomial here)
        c = CFG.chain.torque_poly_coeffs[i]
        assert j.limit.effort == pytest.approx(c * CFG.chain.rated_pressure_pa, rel=1e-12)
        assert j.limit.velocity == pytest.approx(j.limit.effort / j.dynamics.damping)


def test_urdf_mass_and_inertia_are_the_chains():
    robot = _parse()
    chain = Chain(CFG.robot, CFG.chain)
    links = {link.name: link for link in robot.links}
    masses = [links[f"link_{i + 1}"].inertial.mass for i in range(chain.n)]
    assert sum(masses) == pytest.approx(float(chain.inertia.mass.sum()), rel=1e-12)
    np.testing.assert_allclose(masses, chain.inertia.mass, rtol=1e-12)
    for i in range(chain.n):
        inertial = links[f"link_{i + 1}"].inertial
        assert inertial.origin.xyz[0] == pytest.approx(chain.inertia.com_x[i], rel=1e-12)
        assert inertial.inertia.izz == pytest.approx(chain.inertia.inertia_com[i], rel=1e-12)
    assert links["fish_body"].inertial is None and links["fin"].inertial is None
    # the fin is visual geometry of its own frame
    (fin_visual,) = links["fin"].visuals
    size = fin_visual.geometry.size
    assert size == pytest.approx(
        [CFG.robot.fin_chord_m, CFG.robot.fin_thickness_m, CFG.robot.fin_span_m]
    )


def test_urdf_inertia_of_a_uniform_bar_is_a_box():
    """Links 1..N-1 are boxes L x t x h: I_xx + I_yy = I_zz + m h^2 / 6 (perpendicular
    axes of a box), with I_zz the chain's."""
    mass, _, inertia = tail_inertias(CFG.robot)
    h = CFG.robot.tail_height_m
    ixx, iyy, izz = inertia[:-1].T
    np.testing.assert_allclose(ixx + iyy, izz + mass[:-1] * h**2 / 6, rtol=1e-12)


def test_urdf_follows_the_config(tmp_path):
    cfg = load_config(
        config_variant(
            tmp_path,
            robot={"n_links": 3, "link_length_m": (0.04, 0.04, 0.04)},
            chain={
                "n_joints": 3,
                "stiffness_nm_per_rad": (1.0, 0.5, 0.25),
                "damping_nms_per_rad": (0.01, 0.02, 0.03),
                "torque_poly_coeffs": (1e-7, 1e-7, 1e-7),
            },
        )
    )
    robot = _parse(cfg)
    assert [j.name for j in robot.joints if j.type == "revolute"] == joint_names(3)
    assert [j.origin.xyz[0] for j in robot.joints] == [0.0, -0.04, -0.04, -0.04]
    assert [j.dynamics.damping for j in robot.joints if j.dynamics] == [0.01, 0.02, 0.03]


def _compose(transforms):
    """World poses (x, y, angle) of each child, planar (rotations about z only)."""
    poses = {"fish_body": (0.0, 0.0, 0.0)}
    for t in transforms:
        x, y, a = poses[t.parent]
        tx, ty, _ = t.translation
        angle = 2 * math.atan2(t.rotation[2], t.rotation[3])
        poses[t.child] = (
            x + math.cos(a) * tx - math.sin(a) * ty,
            y + math.sin(a) * tx + math.cos(a) * ty,
            a + angle,
        )
    return poses


def test_joint_transforms_compose_to_the_chains_link_poses():
    chain = Chain(CFG.robot, CFG.chain)
    q = np.array([0.05, -0.1, 0.2, 0.3])
    phi, r = chain.joint_positions(q)
    poses = _compose(frames.joint_transforms(CFG.robot, q, 7) + frames.static_transforms(CFG.robot))
    for i in range(chain.n):
        x, y, a = poses[f"link_{i + 1}"]
        assert (x, y) == pytest.approx(tuple(r[i]), abs=1e-15)
        assert a == pytest.approx(phi[i], abs=1e-15)
    x, y, _ = poses["fin"]
    assert (x, y) == pytest.approx(tuple(r[-1]), abs=1e-15)  # the end of bar N
    with pytest.raises(ValueError, match="expected 4 joint positions"):
        frames.joint_transforms(CFG.robot, [0.0], 0)


def _sample():
    return frames.joint_transforms(CFG.robot, [0.01, 0.02, -0.03, 0.04], 1_020_000_000) + [
        frames.odometry_transform(5, "world", "fish_body", (1.0, -2.0, 0.0), (0, 0, 0.6, 0.8))
    ]


def test_tfmessage_cdr_decodes_with_rosbags():
    ours = _sample()
    msg = TS.deserialize_cdr(tfmsg.encode(ours), tfmsg.TYPE_NAME)
    assert len(msg.transforms) == len(ours)
    for t, m in zip(ours, msg.transforms, strict=True):
        assert m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == t.stamp_ns
        assert (m.header.frame_id, m.child_frame_id) == (t.parent, t.child)
        tr, rot = m.transform.translation, m.transform.rotation
        assert (tr.x, tr.y, tr.z) == t.translation
        assert (rot.x, rot.y, rot.z, rot.w) == t.rotation
    # and back: rosbags' bytes decode to the same transforms
    assert tfmsg.decode(bytes(TS.serialize_cdr(msg, tfmsg.TYPE_NAME))) == ours
    assert tfmsg.decode(tfmsg.encode([])) == []
    with pytest.raises(ValueError, match="truncated"):
        tfmsg.decode(tfmsg.encode(ours)[:40])


def test_tfmessage_definition_and_hash_are_shipped_and_reproducible():
    text = msgdefs.message_definition(tfmsg.TYPE_NAME)
    assert text.startswith("geometry_msgs/TransformStamped[] transforms\n")
    assert "MSG: geometry_msgs/TransformStamped" in text and "MSG: std_msgs/Header" in text
    shipped = json.loads((tfmsg.SHARE_DIR / "tf2_msgs/msg/TFMessage.json").read_text())
    assert shipped == tfmsg.type_description()
    assert msgdefs.type_hash(tfmsg.TYPE_NAME) == shipped["type_hashes"][0]["hash_string"]
    # the hashing reproduces an installed type of the same shape (one nested sequence)
    from rosidl_generator_type_description import calculate_type_hash

    for share in msgdefs.share_dirs():
        path = share / "visualization_msgs/msg/MarkerArray.json"
        if path.is_file():
            doc = json.loads(path.read_text())
            assert (
                calculate_type_hash(doc["type_description_msg"])
                == doc["type_hashes"][0]["hash_string"]
            )
            break
    else:
        pytest.fail("visualization_msgs is not installed")
