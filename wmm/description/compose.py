"""Mount a URDF arm on the wmm platform: one URDF, the platform's joints, a torch on the arm's tool.

:func:`compose_urdf` renders the platform without the thesis's arm (the xacro's
``arm:=none``: the same virtual base and terrain joints, body, wheels and caster),
validates the arm's URDF with :func:`~wmm.description.validate.validate_urdf_text`
before any parser sees it, and merges the arm's links and joints into the tree:

- a fixed joint ``arm_mount`` from the platform link to the arm's root link, at the
  mount pose (:attr:`ArmMount.xyz`, :attr:`ArmMount.rpy`; by default on the deck's
  top above C, :func:`default_mount_xyz`);
- a fixed joint ``torch_mount`` from the tool frame's link to a ``torch`` link whose
  z is the tool's z turned by :attr:`ArmMount.torch_tilt` about the tool's x, and
  ``torch_tip`` a ``torch_length`` (a description parameter) along it: the frames
  the rest of wmm finds;
- an arm's name that clashes with the platform's (``world``, say) gets
  :attr:`ArmMount.prefix`; joints off the chain from the arm's root to the tool (fingers, a
  gripper) are locked at 0 (made fixed), continuous joints on the chain become
  revolute within +-2 pi (one entry in q each);
- meshes keep their paths (``package://`` paths resolve against the arm's
  package folders, relative ones are made absolute); a visual or collision element
  whose mesh cannot be found is dropped with a warning. Kinematics never need them.

The result goes through Pinocchio like wmm's own URDF (:func:`~wmm.description.load.load_urdf_models`).
"""

from __future__ import annotations

import copy
import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wmm.description.arms import ArmSource, KnownArm, arm_source
from wmm.description.parameters import Parameters
from wmm.description.render import render_urdf
from wmm.description.validate import validate_urdf_text
from wmm.exceptions import ArmNotSupported, FrameNotFound, ParameterError, check_finite

logger = logging.getLogger(__name__)

_MOVABLE = frozenset({"revolute", "continuous", "prismatic"})
_OWN_NAMES = ("arm_mount", "torch_mount", "torch", "torch_tip_joint", "torch_tip")


def default_mount_xyz(params: Parameters) -> tuple[float, float, float]:
    """The default mount: on the deck's top, above C: (0, 0, r + deck_height) [m] in the platform frame."""
    return (0.0, 0.0, float(params["r"]) + float(params["deck_height"]))


@dataclass(frozen=True)
class ArmMount:
    """An arm to mount on the platform, and how.

    Attributes:
        arm: an example-robot-data name (``ur5``, ``panda``, ``z1``, ...) or the path of a URDF file.
        tool_frame: the link to mount the torch on; the known arm's default if None
            (required for an arm given by file).
        xyz: the arm's root in the platform frame [m]; :func:`default_mount_xyz` if None.
        rpy: the arm's root orientation, roll, pitch, yaw about the platform's fixed axes [rad].
        torch_tilt: the torch axis from the tool's z, about the tool's x [rad] (after
            ``tool_rpy``).
        tool_rpy: the torch's orientation on the tool frame before its tilt [rad]; the
            known arm's default (zero, or a quarter turn where the tool's approach axis
            is its x) if None.
        start: the start posture of the arm's joints [rad or m], base to tool; if None,
            solved for by the IK of :mod:`wmm.robot.posture`.
        prefix: put before each name of the arm that clashes with the platform's
            (``world``, say), until it no longer clashes.
    """

    arm: str
    tool_frame: str | None = None
    xyz: tuple[float, float, float] | None = None
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torch_tilt: float = 0.0
    tool_rpy: tuple[float, float, float] | None = None
    start: tuple[float, ...] | None = None
    prefix: str = "arm_"

    def __post_init__(self) -> None:
        if not isinstance(self.arm, str) or not self.arm.strip():
            raise ParameterError("arm", self.arm, "an example-robot-data name or the path of a URDF file")
        if self.xyz is not None:
            object.__setattr__(self, "xyz", _numbers("mount xyz", self.xyz, 3))
        object.__setattr__(self, "rpy", _numbers("mount rpy", self.rpy, 3))
        object.__setattr__(self, "torch_tilt", check_finite("torch_tilt", self.torch_tilt))
        if self.tool_rpy is not None:
            object.__setattr__(self, "tool_rpy", _numbers("tool rpy", self.tool_rpy, 3))
        if self.start is not None:
            object.__setattr__(self, "start", _numbers("start", self.start, None))

    @classmethod
    def from_description(cls, described: Mapping[str, Any]) -> ArmMount:
        """The mount :meth:`describe` described (read back from a result's metadata).

        Raises:
            ParameterError: a description without ``arm`` or with bad values.
        """
        if "arm" not in described:
            raise ParameterError("arm", dict(described), "a mount description with an 'arm' entry")
        xyz, tool_rpy, start = (described.get(key) for key in ("xyz", "tool_rpy", "start"))
        return cls(
            str(described["arm"]),
            tool_frame=described.get("tool_frame"),
            xyz=None if xyz is None else tuple(xyz),
            rpy=tuple(described.get("rpy") or (0.0, 0.0, 0.0)),
            torch_tilt=float(described.get("torch_tilt") or 0.0),
            tool_rpy=None if tool_rpy is None else tuple(tool_rpy),
            start=None if start is None else tuple(start),
        )

    def describe(self) -> dict[str, object]:
        """The mount in JSON types, for a result's metadata."""
        return {
            "arm": self.arm,
            "tool_frame": self.tool_frame,
            "xyz": None if self.xyz is None else list(self.xyz),
            "rpy": list(self.rpy),
            "torch_tilt": self.torch_tilt,
            "tool_rpy": None if self.tool_rpy is None else list(self.tool_rpy),
            "start": None if self.start is None else list(self.start),
        }


@dataclass(frozen=True)
class ComposedArm:
    """The composed URDF and what wmm needs to know of its arm.

    Attributes:
        urdf: the URDF text of the platform with the arm and torch.
        name: the arm's name.
        arm_joints: the arm's actuated joints, base to tool (names in the composed URDF).
        tool_frame: the tool link's name in the composed URDF.
        package_dirs: folders that resolve the arm's ``package://`` mesh paths.
        reach: an upper bound of the distance mount to torch tip [m] (the chain's lengths).
        known: the known arm's defaults, if any.
    """

    urdf: str
    name: str
    arm_joints: tuple[str, ...]
    tool_frame: str
    package_dirs: tuple[str, ...]
    reach: float
    known: KnownArm | None = None


def compose_urdf(mount: ArmMount, params: Parameters | None = None) -> ComposedArm:
    """The URDF of the platform with ``mount``'s arm on it (the module's docstring says how).

    Args:
        mount: the arm, its mount pose and torch.
        params: the platform's description parameters; the defaults if None.

    Raises:
        DescriptionError: an arm that cannot be read or is not valid URDF (the message
            says what was found: the position of an XML error, the joints of a cycle).
        FrameNotFound: no such tool frame; it lists the arm's links.
        ArmNotSupported: an arm with no actuated joint before the tool, or a floating
            or planar joint on it.
    """
    params = params if params is not None else Parameters.defaults()
    source = arm_source(mount.arm)
    summary = validate_urdf_text(source.text, source=source.source)
    tool = mount.tool_frame or (source.known.tool_frame if source.known is not None else None)
    if tool is None or tool not in summary.links:
        kind = f"tool frame (link) in {source.source}"
        raise FrameNotFound(tool or "(none given)", summary.links, kind=kind)
    arm = ET.fromstring(source.text)
    platform = ET.fromstring(render_urdf(params, arm="none"))
    renamed = _renaming(platform, arm, mount.prefix)
    if renamed:
        logger.info("arm %s: names that clash with the platform's renamed: %s", source.name, renamed)
    joints = {el.get("name", ""): el for el in arm.findall("joint")}
    parent_joint = {el.find("child").get("link"): el for el in joints.values()}  # type: ignore[union-attr]
    chain: list[ET.Element] = []
    link = tool
    while link in parent_joint:
        joint = parent_joint[link]
        chain.append(joint)
        link = joint.find("parent").get("link", "")  # type: ignore[union-attr]
    chain.reverse()
    arm_joints = _prepare_joints(source, joints, chain)
    reach = float(params["torch_length"]) + sum(_origin_length(joint) for joint in chain)
    merged = _merge(platform, arm, source, renamed, summary.root, mount, params)
    tool_rpy = mount.tool_rpy or (source.known.tool_rpy if source.known is not None else (0.0, 0.0, 0.0))
    _add_torch(merged, renamed.get(tool, tool), _torch_rpy(tool_rpy, mount.torch_tilt), params)
    text = _serialise(merged, source.name, mount, params)
    return ComposedArm(
        urdf=text,
        name=source.name,
        arm_joints=tuple(renamed.get(name, name) for name in arm_joints),
        tool_frame=renamed.get(tool, tool),
        package_dirs=source.package_dirs,
        reach=reach,
        known=source.known,
    )


def _renaming(platform: ET.Element, arm: ET.Element, prefix: str) -> dict[str, str]:
    """New names for the arm's links, joints and materials that clash with the platform's."""
    taken = {el.get("name", "") for el in platform if el.tag in ("link", "joint", "material")}
    taken |= set(_OWN_NAMES)
    names = {el.get("name", "") for el in arm if el.tag in ("link", "joint", "material")}
    renamed: dict[str, str] = {}
    for name in sorted(names & taken):
        new = prefix + name
        while new in taken or new in names:
            new = prefix + new
        renamed[name] = new
        taken.add(new)
    return renamed


def _prepare_joints(source: ArmSource, joints: dict[str, ET.Element], chain: list[ET.Element]) -> list[str]:
    """Lock off-chain joints, make chain continuous joints revolute; the chain's movable joints."""
    on_chain = {id(joint) for joint in chain}
    locked = []
    for name, joint in joints.items():
        kind = joint.get("type", "")
        if id(joint) in on_chain:
            if kind in ("floating", "planar"):
                raise ArmNotSupported(
                    f"arm {source.name}: joint {name!r} is {kind}; a mounted arm's joints must be "
                    "revolute, continuous or prismatic",
                    arm=source.name,
                )
            if kind == "continuous":
                joint.set("type", "revolute")
                limit = joint.find("limit")
                if limit is None:
                    limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
                limit.set("lower", repr(-2.0 * math.pi))
                limit.set("upper", repr(2.0 * math.pi))
        elif kind in _MOVABLE | {"floating", "planar"}:
            joint.set("type", "fixed")
            for tag in ("mimic", "limit", "axis"):
                for child in joint.findall(tag):
                    joint.remove(child)
            locked.append(name)
    if locked:
        logger.warning("arm %s: joints off the tool's chain locked at 0: %s", source.name, ", ".join(locked))
    movable = [joint.get("name", "") for joint in chain if joint.get("type") in _MOVABLE]
    if not movable:
        raise ArmNotSupported(
            f"arm {source.name}: no revolute or prismatic joint between its root and the tool frame",
            arm=source.name,
        )
    return movable


def _merge(
    platform: ET.Element,
    arm: ET.Element,
    source: ArmSource,
    renamed: dict[str, str],
    root: str,
    mount: ArmMount,
    params: Parameters,
) -> ET.Element:
    dropped = 0
    for el in arm:
        if el.tag not in ("link", "joint", "material"):
            continue  # transmission, gazebo, ...: not kinematics
        item = copy.deepcopy(el)
        if renamed:
            _rename(item, renamed)
        if item.tag == "link":
            dropped += _resolve_meshes(item, source)
        platform.append(item)
    if dropped:
        logger.warning(
            "arm %s: %d visual or collision geometries dropped, their meshes not found", source.name, dropped
        )
    xyz = mount.xyz if mount.xyz is not None else default_mount_xyz(params)
    joint = ET.SubElement(platform, "joint", name="arm_mount", type="fixed")
    ET.SubElement(joint, "parent", link="platform")
    ET.SubElement(joint, "child", link=renamed.get(root, root))
    ET.SubElement(joint, "origin", xyz=_text(xyz), rpy=_text(mount.rpy))
    return platform


def _rename(item: ET.Element, renamed: dict[str, str]) -> None:
    name = item.get("name", "")
    item.set("name", renamed.get(name, name))
    for el, attribute in (
        *((el, "link") for tag in ("parent", "child") for el in item.findall(tag)),
        *((el, "joint") for el in item.findall("mimic")),
        *((el, "name") for el in item.iter("material") if el is not item),
    ):
        value = el.get(attribute)
        if value is not None:
            el.set(attribute, renamed.get(value, value))


def _resolve_meshes(link: ET.Element, source: ArmSource) -> int:
    """Make relative mesh paths absolute; drop geometries whose mesh is not found; the count dropped."""
    dropped = 0
    for tag in ("visual", "collision"):
        for part in link.findall(tag):
            mesh = part.find("geometry/mesh")
            if mesh is None:
                continue
            filename = mesh.get("filename", "")
            found = _find_mesh(filename, source)
            if found is None:
                link.remove(part)
                dropped += 1
            elif not filename.startswith("package://"):
                mesh.set("filename", str(found))
    return dropped


def _find_mesh(filename: str, source: ArmSource) -> Path | None:
    if filename.startswith("package://"):
        relative = filename[len("package://") :]
        for folder in source.package_dirs:
            if (Path(folder) / relative).is_file():
                return Path(folder) / relative
        return None
    path = Path(filename.removeprefix("file://"))
    path = path if path.is_absolute() else source.folder / path
    return path if path.is_file() else None


def _torch_rpy(tool_rpy: tuple[float, float, float], tilt: float) -> tuple[float, float, float]:
    """Roll, pitch, yaw [rad] of R(tool_rpy) R_x(tilt): the torch in the tool frame."""
    import numpy as np
    import pinocchio as pin

    rotation = pin.rpy.rpyToMatrix(*tool_rpy) @ pin.rpy.rpyToMatrix(tilt, 0.0, 0.0)
    roll, pitch, yaw = (float(x) for x in pin.rpy.matrixToRpy(np.asarray(rotation)))
    return roll, pitch, yaw


def _add_torch(urdf: ET.Element, tool: str, rpy: tuple[float, float, float], params: Parameters) -> None:
    length, mass = float(params["torch_length"]), float(params["torch_mass"])
    radius = 0.3 * length
    joint = ET.SubElement(urdf, "joint", name="torch_mount", type="fixed")
    ET.SubElement(joint, "parent", link=tool)
    ET.SubElement(joint, "child", link="torch")
    ET.SubElement(joint, "origin", xyz="0 0 0", rpy=_text(rpy))
    torch = ET.SubElement(urdf, "link", name="torch")
    visual = ET.SubElement(torch, "visual")
    ET.SubElement(visual, "origin", xyz=_text((0.0, 0.0, 0.5 * length)), rpy="0 0 0")
    geometry = ET.SubElement(visual, "geometry")
    ET.SubElement(geometry, "cylinder", radius=repr(radius), length=repr(length))
    ET.SubElement(visual, "material", name="torch_red")
    inertial = ET.SubElement(torch, "inertial")
    ET.SubElement(inertial, "origin", xyz=_text((0.0, 0.0, 0.5 * length)), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(mass))
    side = mass * (3.0 * radius * radius + length * length) / 12.0  # solid cylinder about its centre
    ET.SubElement(
        inertial, "inertia", ixx=repr(side), ixy="0", ixz="0", iyy=repr(side), iyz="0",
        izz=repr(mass * radius * radius / 2.0),
    )  # fmt: skip
    tip = ET.SubElement(urdf, "joint", name="torch_tip_joint", type="fixed")
    ET.SubElement(tip, "parent", link="torch")
    ET.SubElement(tip, "child", link="torch_tip")
    ET.SubElement(tip, "origin", xyz=_text((0.0, 0.0, length)), rpy="0 0 0")
    ET.SubElement(urdf, "link", name="torch_tip")


def _serialise(urdf: ET.Element, name: str, mount: ArmMount, params: Parameters) -> str:
    ET.indent(urdf, space="  ")
    overrides = params.overrides()
    listed = ", ".join(f"{key}={value!r}" for key, value in overrides.items()) or "none"
    where = "default" if mount.xyz is None else _text(mount.xyz)
    banner = (
        f"<!-- Generated by wmm: arm {name} mounted on the platform of robot_description/urdf/"
        f"wmm.urdf.xacro (arm:=none) at xyz {where} rpy {_text(mount.rpy)}; parameters changed: {listed} -->"
    )
    return '<?xml version="1.0" ?>\n' + banner + "\n" + ET.tostring(urdf, encoding="unicode") + "\n"


def _origin_length(joint: ET.Element) -> float:
    origin = joint.find("origin")
    if origin is None:
        return 0.0
    return math.dist([float(x) for x in origin.get("xyz", "0 0 0").split()], (0.0, 0.0, 0.0))


def _numbers(name: str, values: object, count: int | None) -> tuple[float, ...]:
    try:
        items: tuple[object, ...] = tuple(values)  # type: ignore[arg-type]
    except TypeError:
        raise ParameterError(name, values, "a sequence of numbers") from None
    if (count is not None and len(items) != count) or not items:
        raise ParameterError(name, values, f"{count or 'one or more'} numbers")
    return tuple(check_finite(f"{name}[{k}]", x) for k, x in enumerate(items))


def _text(values: tuple[float, ...]) -> str:
    return " ".join(repr(float(x)) for x in values)
