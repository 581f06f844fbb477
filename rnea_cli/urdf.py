"""URDF to a robot spec: the same validated, immutable Robot that a YAML spec with explicit frames gives.

A URDF is a tree of links joined by joints. This module reads it, picks the serial chain the engine
runs on, and writes that chain as the data of a ``convention: frames`` spec, which then goes through
the very schema and builder a YAML file does (``spec.spec_from_document``), so a URDF, the YAML that
``rnea convert`` writes from it, and the engine agree by construction.

* **Chain.** The root link is the one that is no joint's child; its own mass is the fixed base, which
  fixed-base inverse dynamics ignores. The chain is the path from the root to ``tip`` (``--tip LINK``),
  or, without a tip, the one path that holds every movable joint (a tree that branches into movable
  joints needs a tip; the error lists the leaf links).
* **Fixed joints are merged**: a fixed child link's mass, CoM and inertia are folded into the link it
  hangs on (rotated, moved, parallel-axis theorem), so no massless dummy link reaches the engine.
  Movable joints off the chain (the other finger, the other legs) are locked at q = 0 (a mimic joint
  there at its offset) and their links folded in the same way; a warning lists them.
* **Joints**: revolute and continuous become revolute, prismatic stays prismatic; origin (xyz, rpy:
  parent link frame → joint frame, R = Rz(yaw)·Ry(pitch)·Rx(roll)) and axis (in the joint frame) are
  the spec's ``origin`` and ``axis``, with the origins of merged fixed joints composed into them.
  Floating, planar and mimic joints on the chain are errors naming the joint.
* **Inertia**: URDF gives it about the CoM in the ``<inertial><origin>`` frame, which may be rotated;
  it is rotated into the link frame (I_link = R I Rᵀ) and the CoM moved to the origin's xyz.

The XML is read by defusedxml's hardened expat reader (no entity declarations, no external
references, so no entity-expansion bomb and no file or network access); a small handler keeps the
element tree with line numbers. Meshes and every other file the URDF names are never opened. Every
problem is one ``FILE:LINE: what is wrong (what is allowed)`` line via :class:`SpecError`.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from . import frames
from . import files
from .errors import Location, SpecError, SpecWarning
from .inertia import inertia_problem
from .schema import suggest
from .yaml_source import Document

MAX_BYTES = 50 * 1024 * 1024  # the largest published URDFs (full humanoids) are a few MB
MAX_ELEMENTS = 2_000_000
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVABLE = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}
SUPPORTED = "revolute, continuous, prismatic and fixed joints; floating, planar and mimic joints are not supported"
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


# --- XML with line numbers ----------------------------------------------------------------------

@dataclass
class Element:
    tag: str
    attrib: dict[str, str]
    line: int
    children: list["Element"] = field(default_factory=list)

    def first(self, tag: str) -> "Element | None":
        return next((child for child in self.children if child.tag == tag), None)

    def all(self, tag: str) -> list["Element"]:
        return [child for child in self.children if child.tag == tag]


def _xml_tree(data: bytes, file: str) -> Element:
    import xml.sax
    import xml.sax.handler
    import xml.sax.xmlreader

    from defusedxml import DefusedXmlException, expatreader

    class Builder(xml.sax.handler.ContentHandler):
        def __init__(self):
            super().__init__()
            self.stack: list[Element] = []
            self.root: Element | None = None
            self.locator = None
            self.count = 0

        def setDocumentLocator(self, locator):
            self.locator = locator

        def line(self) -> int:
            return self.locator.getLineNumber() if self.locator is not None else 1

        def startElement(self, name, attrs):
            self.count += 1
            if self.count > MAX_ELEMENTS:
                raise SpecError(Location(file, self.line()), f"more than {MAX_ELEMENTS} XML elements; not a URDF this tool reads")
            element = Element(name, dict(attrs.items()), self.line())
            if self.stack:
                self.stack[-1].children.append(element)
            else:
                self.root = element
            self.stack.append(element)

        def endElement(self, name):
            self.stack.pop()

    builder = Builder()
    parser = expatreader.create_parser()  # forbids entity declarations and external references
    parser.setContentHandler(builder)
    parser.setFeature(xml.sax.handler.feature_external_ges, False)
    parser.setFeature(xml.sax.handler.feature_external_pes, False)
    source = xml.sax.xmlreader.InputSource(file)
    source.setByteStream(io.BytesIO(data))
    try:
        parser.parse(source)  # (not feed(): parse() hands the handler its locator, for line numbers)
    except xml.sax.SAXParseException as exc:
        raise SpecError(Location(file, exc.getLineNumber()), f"XML syntax: {exc.getMessage()}") from None
    except DefusedXmlException as exc:
        what = {
            "EntitiesForbidden": "an entity declaration",
            "ExternalReferenceForbidden": "an external reference",
            "DTDForbidden": "a document type declaration",
        }.get(type(exc).__name__, "a forbidden XML construct")
        raise SpecError(
            Location(file, builder.line()),
            f"{what} (refused: a URDF needs no entities or external references, and they can expand "
            "without bound or read other files)",
        ) from None
    if builder.root is None:
        raise SpecError(Location(file, 1), "no XML element (expected a <robot> URDF)")
    return builder.root


def _read_bytes(path: str | Path) -> bytes:
    return files.read_bytes(path, MAX_BYTES, "a URDF")


# --- the URDF's links and joints ----------------------------------------------------------------

@dataclass
class Inertial:
    mass: float
    com: np.ndarray  # (3,) in the link frame
    inertia: np.ndarray  # (3, 3) about the CoM, link axes
    line: int
    problem: SpecError | None = None  # a negative mass or an impossible inertia: raised if the link reaches the engine


@dataclass
class Link:
    name: str
    line: int
    inertial: Inertial | None


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    line: int
    xyz: list[float]
    rpy: list[float]
    origin_line: int
    axis: list[float]  # as written (non-zero for the kinds that use it)
    axis_line: int
    mimic: tuple[str, float, float, int] | None  # (joint, multiplier, offset, line)

    @property
    def origin(self) -> np.ndarray:
        return frames.origin_transform(self.xyz, self.rpy)


class _Reader:
    """The URDF's elements to Links and Joints, every value checked, every error with its line."""

    def __init__(self, file: str):
        self.file = file

    def error(self, line: int | None, message: str) -> SpecError:
        return SpecError(Location(self.file, line), message)

    def numbers(self, element: Element, attribute: str, count: int, owner: str, default=None, need: str = "") -> list[float]:
        text = element.attrib.get(attribute)
        if text is None:
            if default is None:
                raise self.error(element.line, f"{owner}: <{element.tag}> has no {attribute}= attribute{need}")
            return list(default)
        parts = text.split()
        if len(parts) != count or not all(_NUMBER.fullmatch(part) for part in parts):
            expected = "a number" if count == 1 else f"{count} numbers separated by spaces"
            raise self.error(element.line, f'{owner}: <{element.tag} {attribute}="{text}">: expected {expected}')
        values = [float(part) for part in parts]
        if not all(np.isfinite(values)):
            raise self.error(element.line, f'{owner}: <{element.tag} {attribute}="{text}">: numbers must be finite')
        return values

    def name(self, element: Element, what: str) -> str:
        name = element.attrib.get("name")
        if not name:
            raise self.error(element.line, f"<{what}> has no name= attribute (every {what} needs a unique name)")
        return name

    def origin(self, element: Element | None, owner: str) -> tuple[list[float], list[float]]:
        if element is None:
            return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        return (
            self.numbers(element, "xyz", 3, owner, (0.0, 0.0, 0.0)),
            self.numbers(element, "rpy", 3, owner, (0.0, 0.0, 0.0)),
        )

    def link(self, element: Element) -> Link:
        name = self.name(element, "link")
        owner = f"link {name!r}"
        node = element.first("inertial")
        if node is None:
            return Link(name, element.line, None)
        mass_node, tensor_node = node.first("mass"), node.first("inertia")
        if mass_node is None:
            raise self.error(node.line, f'{owner}: <inertial> has no <mass value="..."/> (kg, >= 0)')
        if tensor_node is None:
            raise self.error(node.line, f"{owner}: <inertial> has no <inertia ixx ixy ixz iyy iyz izz/> (kg·m² about the CoM)")
        (mass,) = self.numbers(mass_node, "value", 1, owner, need=" (kg, >= 0)")
        problem = None
        if mass < 0:
            problem = self.error(mass_node.line, f'{owner}: <mass value="{mass_node.attrib["value"]}">: must be >= 0')
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        need = f" (an <inertia> has all of {', '.join(keys)}: kg·m² about the CoM)"
        entries = {key: self.numbers(tensor_node, key, 1, owner, need=need)[0] for key in keys}
        tensor = np.array(
            [
                [entries["ixx"], entries["ixy"], entries["ixz"]],
                [entries["ixy"], entries["iyy"], entries["iyz"]],
                [entries["ixz"], entries["iyz"], entries["izz"]],
            ]
        )
        impossible = inertia_problem(tensor)
        if impossible and problem is None:
            problem = self.error(tensor_node.line, f"{owner}: <inertia>: {impossible} (expected a symmetric positive semi-definite tensor about the CoM)")
        xyz, rpy = self.origin(node.first("origin"), owner)
        R = frames.rpy_matrix(*rpy)
        rotated = R @ tensor @ R.T
        return Link(name, element.line, Inertial(mass, np.array(xyz), (rotated + rotated.T) / 2, node.line, problem))

    def joint(self, element: Element) -> Joint:
        name = self.name(element, "joint")
        owner = f"joint {name!r}"
        kind = element.attrib.get("type")
        if kind not in JOINT_TYPES:
            got = "no type= attribute" if kind is None else f"unknown type {kind!r}"
            hint = suggest(kind, list(JOINT_TYPES)) if kind else ""
            raise self.error(element.line, f"{owner}: {got} ({hint}allowed: {', '.join(JOINT_TYPES)})")
        ends = {}
        for end in ("parent", "child"):
            node = element.first(end)
            if node is None or not node.attrib.get("link"):
                raise self.error(element.line if node is None else node.line, f'{owner}: no <{end} link="..."/> (a joint joins a parent link to a child link)')
            ends[end] = node
        origin_node = element.first("origin")
        xyz, rpy = self.origin(origin_node, owner)
        axis_node = element.first("axis")
        axis = [1.0, 0.0, 0.0] if axis_node is None else self.numbers(axis_node, "xyz", 3, owner, (1.0, 0.0, 0.0))
        if kind in ("revolute", "continuous", "prismatic", "planar"):
            try:
                frames.unit_axis(axis)
            except ValueError:
                text = axis_node.attrib.get("xyz", "") if axis_node is not None else ""
                raise self.error(axis_node.line, f'{owner}: <axis xyz="{text}"> has zero length (a direction in the joint frame, e.g. "0 0 1")') from None
        mimic_node = element.first("mimic")
        mimic = None
        if mimic_node is not None and kind != "fixed":
            leader = mimic_node.attrib.get("joint")
            if not leader:
                raise self.error(mimic_node.line, f'{owner}: <mimic> has no joint= attribute (the joint it follows)')
            (multiplier,) = self.numbers(mimic_node, "multiplier", 1, owner, (1.0,))
            (offset,) = self.numbers(mimic_node, "offset", 1, owner, (0.0,))
            mimic = (leader, multiplier, offset, mimic_node.line)
        return Joint(
            name, kind, ends["parent"].attrib["link"], ends["child"].attrib["link"], element.line, xyz, rpy,
            element.line if origin_node is None else origin_node.line, axis,
            element.line if axis_node is None else axis_node.line, mimic,
        )


@dataclass
class Tree:
    """The URDF as a checked tree: one root, one parent joint per other link, no cycles."""

    file: str
    name: str
    line: int
    links: dict[str, Link]
    joints: dict[str, Joint]
    root: str
    parent_joint: dict[str, Joint]  # child link → the joint above it
    child_joints: dict[str, list[Joint]]  # link → the joints below it, in file order

    @property
    def leaves(self) -> list[str]:
        return [name for name in self.links if not self.child_joints[name]]

    def path(self, tip: str) -> list[Joint]:
        """The joints from the root down to ``tip``."""
        out, link = [], tip
        while link != self.root:
            joint = self.parent_joint[link]
            out.append(joint)
            link = joint.parent
        return out[::-1]


def read_tree(data: bytes | str, file: str) -> Tree:
    """Parse and check a URDF document (bytes or text) into its tree of links and joints."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    root = _xml_tree(data, file)
    reader = _Reader(file)
    if root.tag != "robot":
        raise reader.error(root.line, f"the root element is <{root.tag}> (a URDF has <robot> at its root)")
    links: dict[str, Link] = {}
    for element in root.all("link"):
        link = reader.link(element)
        if link.name in links:
            raise reader.error(element.line, f"duplicate link name {link.name!r} (first at line {links[link.name].line})")
        links[link.name] = link
    if not links:
        raise reader.error(root.line, "the robot has no <link> (a URDF is a tree of links joined by joints)")
    joints: dict[str, Joint] = {}
    for element in root.all("joint"):
        joint = reader.joint(element)
        if joint.name in joints:
            raise reader.error(element.line, f"duplicate joint name {joint.name!r} (first at line {joints[joint.name].line})")
        joints[joint.name] = joint
    names = list(links)
    parent_joint: dict[str, Joint] = {}
    child_joints: dict[str, list[Joint]] = {name: [] for name in links}
    for joint in joints.values():
        for end in ("parent", "child"):
            link = getattr(joint, end)
            if link not in links:
                raise reader.error(joint.line, f"joint {joint.name!r}: {end} link {link!r} is not defined ({suggest(link, names)}a joint joins two <link> elements of the file)")
        if joint.child in parent_joint:
            first = parent_joint[joint.child]
            raise reader.error(
                joint.line,
                f"joint {joint.name!r}: link {joint.child!r} is already the child of joint {first.name!r} (line {first.line}); "
                "a URDF is a tree (one parent joint per link)",
            )
        parent_joint[joint.child] = joint
        child_joints[joint.parent].append(joint)
    _refuse_cycles(reader, links, parent_joint)
    roots = [name for name in links if name not in parent_joint]
    if len(roots) > 1:
        listed = ", ".join(f"{name!r} (line {links[name].line})" for name in roots)
        raise reader.error(links[roots[1]].line, f"several root links, links that are no joint's child: {listed} (a URDF has exactly one root)")
    return Tree(file, root.attrib.get("name") or Path(file).stem, root.line, links, joints, roots[0], parent_joint, child_joints)


def _refuse_cycles(reader: _Reader, links: dict[str, Link], parent_joint: dict[str, Joint]) -> None:
    """With one parent joint per link, a cycle is a walk up the parents that comes back to a link."""
    done: set[str] = set()
    for start in links:
        walk: list[str] = []
        link = start
        while link in parent_joint and link not in done and link not in walk:
            walk.append(link)
            link = parent_joint[link].parent
        if link in walk:  # came back: link → ... → link
            loop = walk[walk.index(link):]
            cycle = [parent_joint[name] for name in reversed(loop)]  # downwards, parent to child
            last = max(cycle, key=lambda joint: joint.line)
            if len(cycle) == 1:
                raise reader.error(last.line, f"joint {last.name!r} makes link {last.child!r} its own child; a URDF is a tree")
            chain = " → ".join(repr(name) for name in [cycle[0].parent] + [joint.child for joint in cycle])
            raise reader.error(
                last.line,
                f"joints {', '.join(repr(joint.name) for joint in cycle)} form a cycle ({chain}); a URDF is a tree",
            )
        done.update(walk)


# --- the chain, merged ----------------------------------------------------------------------------

def _lock(joint: Joint) -> np.ndarray:
    """The motion of a joint off the chain, locked at q = 0 (a mimic joint at its offset)."""
    T = np.eye(4)
    value = joint.mimic[2] if joint.mimic is not None else 0.0
    if value == 0.0 or joint.type not in MOVABLE:
        return T
    axis = np.array(frames.unit_axis(joint.axis))
    if MOVABLE[joint.type] == "prismatic":
        T[:3, 3] = value * axis
    else:
        A = frames.align_z(axis)
        c, s = np.cos(value), np.sin(value)
        T[:3, :3] = A @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ A.T
    return T


def _merged(parts: list[tuple[Inertial, np.ndarray]]) -> tuple[float, list[float], np.ndarray]:
    """Mass, CoM and inertia about it (head-link axes) of rigidly joined links, each (inertial, head ← link)."""
    if len(parts) == 1 and parts[0][1] is None:  # the head link alone: its numbers as written
        own = parts[0][0]
        return own.mass, [float(x) for x in own.com], own.inertia
    placed = []
    for inertial, T in parts:
        if T is None:
            placed.append((inertial.mass, inertial.com, inertial.inertia))
        else:
            R, p = T[:3, :3], T[:3, 3]
            placed.append((inertial.mass, R @ inertial.com + p, R @ inertial.inertia @ R.T))
    mass = sum(m for m, _, _ in placed)
    com = sum(m * c for m, c, _ in placed) / mass if mass > 0 else placed[0][1]
    inertia = np.zeros((3, 3))
    for m, c, I in placed:
        d = c - com
        inertia += I + m * (d @ d * np.eye(3) - np.outer(d, d))  # parallel-axis theorem
    return float(mass), [float(x) for x in com], (inertia + inertia.T) / 2


def _six(I: np.ndarray) -> list[float]:
    """[Ixx, Iyy, Izz, Ixy, Iyz, Ixz], the spec's 6-vector order."""
    return [float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), float(I[0, 1]), float(I[1, 2]), float(I[0, 2])]


def _default_tip(tree: Tree) -> str:
    """The end of the one path that holds every movable joint; an error if the tree branches into several."""
    movable_below: dict[str, bool] = {}
    order = [tree.root]
    for link in order:  # breadth first, then bottom-up
        order.extend(joint.child for joint in tree.child_joints[link])
    for link in reversed(order):
        movable_below[link] = any(
            joint.type != "fixed" or movable_below[joint.child] for joint in tree.child_joints[link]
        )
    link = tree.root
    while True:
        onward = [j for j in tree.child_joints[link] if j.type != "fixed" or movable_below[j.child]]
        if not onward:
            return link
        if len(onward) > 1:
            raise SpecError(
                Location(tree.file, tree.links[link].line),
                f"the robot branches at link {link!r} into joints {', '.join(repr(j.name) for j in onward)}, each with "
                f"movable joints on its side; the engine needs one serial chain: choose it with --tip LINK "
                f"(leaf links: {', '.join(tree.leaves)})",
            )
        link = onward[0].child


@dataclass(frozen=True)
class Chain:
    """What a URDF becomes: spec data (``convention: frames``), where each part came from, and notes."""

    data: dict
    document: Document
    root: str
    tip: str
    heads: tuple[str, ...]  # per joint: the URDF link it moves (its mass includes what is merged into it)
    merged: tuple[str, ...]  # links folded into a moving link (fixed joints and locked branches)
    locked: tuple[str, ...]  # movable joints off the chain, locked at q = 0
    warnings: tuple[SpecWarning, ...]


def chain(tree: Tree, tip: str | None = None) -> Chain:
    """The serial chain from the root to ``tip`` (default: the one movable path) as frames-spec data."""
    source = f"{tree.file} (URDF" + ("" if tip is None else f", chain to link {tip!r}") + ")"
    if tip is None:
        tip = _default_tip(tree)
    elif tip not in tree.links:
        names = list(tree.links)
        raise SpecError(
            Location("--tip"),
            f"no link named {tip!r} in {tree.file} ({suggest(tip, names)}leaf links: {', '.join(tree.leaves)})",
        )
    path = tree.path(tip)
    moving = [joint for joint in path if joint.type != "fixed"]
    if not moving and tip == tree.root and not any(j.type != "fixed" for j in tree.joints.values()):
        raise SpecError(
            Location(tree.file, tree.line),
            "the robot has no movable joint (a chain needs at least one revolute, continuous or prismatic joint)",
        )
    if not moving:
        raise SpecError(
            Location(tree.file, tree.links[tip].line),
            f"no movable joint between the root link {tree.root!r} and link {tip!r} (a chain needs at least one "
            "revolute, continuous or prismatic joint)",
        )
    on_chain = {joint.name for joint in moving}
    for joint in moving:
        if joint.type not in MOVABLE:
            raise SpecError(
                Location(tree.file, joint.line),
                f"joint {joint.name!r} on the chain to link {tip!r} is {joint.type} (allowed: {SUPPORTED})",
            )
        if joint.mimic is not None:
            raise SpecError(
                Location(tree.file, joint.mimic[3]),
                f"joint {joint.name!r} on the chain to link {tip!r} mimics joint {joint.mimic[0]!r} (allowed: {SUPPORTED})",
            )
    for joint in tree.joints.values():
        if joint.mimic is not None and joint.mimic[0] in on_chain:
            raise SpecError(
                Location(tree.file, joint.mimic[3]),
                f"joint {joint.name!r} mimics joint {joint.mimic[0]!r}, which is on the chain to link {tip!r} "
                f"(allowed: {SUPPORTED}; off the chain, joints are locked at q = 0)",
            )

    # Every link's body (0 = the fixed base, k = moved by chain joint k) and its place in the body's head link.
    index = {joint.name: k for k, joint in enumerate(moving, start=1)}
    heads = [tree.root] + [joint.child for joint in moving]
    body: dict[str, tuple[int, np.ndarray | None]] = {tree.root: (0, None)}  # None: the head itself
    order, locked, merged = [tree.root], [], []
    for link in order:
        b, T = body[link]
        for joint in tree.child_joints[link]:
            order.append(joint.child)
            if joint.name in index:
                body[joint.child] = (index[joint.name], None)
                continue
            if joint.type != "fixed":
                locked.append(joint.name)
            if b > 0:
                merged.append(joint.child)
            above = np.eye(4) if T is None else T
            body[joint.child] = (b, above @ joint.origin @ _lock(joint))

    joints, values = [], {}
    for k, joint in enumerate(moving, start=1):
        _, T_parent = body[joint.parent]
        if T_parent is None:  # the parent link is the previous body's head: the URDF's numbers as written
            xyz, rpy = [float(x) for x in joint.xyz], [float(x) for x in joint.rpy]
        else:
            xyz, rpy = frames.origin_of(T_parent @ joint.origin)
        parts = [(tree.links[link].inertial, T) for link, (b, T) in body.items() if b == k and tree.links[link].inertial]
        head = tree.links[joint.child]
        if not parts:
            raise SpecError(
                Location(tree.file, head.line),
                f"link {head.name!r} has no <inertial>, nor has any link fixed to it (the link that joint {joint.name!r} "
                'moves needs its mass, CoM and inertia; for a massless link write <mass value="0"/> and a zero <inertia>)',
            )
        for inertial, _ in sorted(parts, key=lambda part: part[0].line):
            if inertial.problem is not None:  # (on the fixed base, the same problem is harmless: never used)
                raise inertial.problem
        mass, com, inertia = _merged(parts)
        joints.append({
            "name": joint.name,
            "type": MOVABLE[joint.type],
            "origin": {"xyz": xyz, "rpy": rpy},
            "axis": [float(x) for x in joint.axis],
            "mass": mass,
            "com": com,
            "inertia": _six(inertia),
        })
        at = (head.inertial or parts[0][0]).line
        i = k - 1
        values.update({
            ("joints", i): (joint.line, None), ("joints", i, "name"): (joint.line, None),
            ("joints", i, "type"): (joint.line, None), ("joints", i, "origin"): (joint.origin_line, None),
            ("joints", i, "axis"): (joint.axis_line, None), ("joints", i, "mass"): (at, None),
            ("joints", i, "com"): (at, None), ("joints", i, "inertia"): (at, None),
        })
    data = {
        "name": tree.name,
        "source": source,
        "convention": frames.CONVENTION,
        "gravity": [0.0, 0.0, -9.81],
        "joints": joints,
    }
    values[()] = (tree.line, None)
    found = []
    if locked:
        first = tree.joints[locked[0]]
        found.append(SpecWarning(
            Location(tree.file, first.line),
            f"joints off the chain to link {tip!r}, locked at q = 0 and carried as rigid bodies: {', '.join(locked)}",
        ))
    return Chain(data, Document(tree.file, data, values), tree.root, tip, tuple(heads[1:]), tuple(merged), tuple(locked), tuple(found))


# --- loading ------------------------------------------------------------------------------------

def parse_urdf(data: bytes | str, file: str = "<urdf>", *, tip: str | None = None, strict: bool = False):
    """A URDF document as a validated :class:`~rnea_cli.spec.Spec` (no states; a URDF has none)."""
    return spec_of(chain(read_tree(data, file), tip), strict=strict)


def spec_of(found: Chain, *, strict: bool = False):
    """The Spec of a chain: its data through the spec schema and builder, problems named in URDF terms."""
    from .spec import spec_from_document

    file = found.document.file
    fields = {f"joints[{i}].{key}": f"link {head!r}" for i, head in enumerate(found.heads) for key in ("mass", "com", "inertia")}
    fields.update({f"joints[{i}].{key}": f"joint {joint['name']!r}" for i, joint in enumerate(found.data["joints"]) for key in ("name", "type", "origin", "axis")})
    try:
        spec = spec_from_document(found.document, Path(file).stem, strict=strict)
    except SpecError as error:  # in URDF terms, not the spec's
        raise SpecError(error.location, error.message, fields.get(error.field, error.field)) from None
    warnings = list(found.warnings) + [replace(w, field=fields.get(w.field, w.field)) for w in spec.warnings]
    return replace(spec, warnings=tuple(warnings))


def load_urdf(path: str | Path, *, tip: str | None = None, strict: bool = False):
    """Read a URDF file as a Spec: its serial chain (to ``tip``, a link name) with fixed joints merged."""
    return parse_urdf(_read_bytes(path), str(path), tip=tip, strict=strict)


def convert(path: str | Path, *, tip: str | None = None, strict: bool = False):
    """(YAML text of the explicit-frames spec, the Spec it describes) for a URDF or a YAML spec file."""
    from .spec import is_urdf, load_any

    if not is_urdf(path):
        spec = load_any(path, strict=strict, tip=tip)
        return frames.frames_yaml(frames.frames_data(spec)), spec
    found = chain(read_tree(_read_bytes(path), str(path)), tip)
    spec = spec_of(found, strict=strict)
    notes = [
        "",
        f"From the URDF {path}: the chain from its root link {found.root!r} to link {found.tip!r}. The root",
        "link and what is fixed to it are the fixed base, whose mass fixed-base inverse dynamics ignores.",
    ]
    if found.merged:
        notes.append(f"Folded into the link they are fixed to (mass, CoM, inertia combined): {', '.join(found.merged)}.")
    if found.locked:
        notes.append(f"Of those, hanging by movable joints off the chain, locked at q = 0: {', '.join(found.locked)}.")
    return frames.frames_yaml(found.data, notes), spec

