"""The scene as meshcat's server keeps it, recorded in memory: what a static HTML file replays.

meshcat's server stores the last object, transform, properties and animation of
every node of its scene tree and replays them to each browser that connects.
:class:`SceneRecorder` is a meshcat "window" (the object a ``meshcat.Visualizer``
sends its commands to) that keeps the same tree without any server, and can
forward every command to a live window as well.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, Protocol


class Window(Protocol):
    """What a ``meshcat.Visualizer`` sends its commands to."""

    def send(self, command: Any) -> None:
        """Deliver one meshcat command (an object with ``lower()``)."""


class _Node(dict):  # name -> _Node
    __slots__ = ("object", "properties", "transform")

    def __init__(self) -> None:
        super().__init__()
        self.object: bytes | None = None
        self.properties: list[bytes] = []
        self.transform: bytes | None = None

    def find(self, path: list[str]) -> _Node:
        node = self
        for name in path:
            node = node.setdefault(name, _Node())
        return node

    def walk(self) -> Iterator[_Node]:
        yield self
        for child in self.values():
            yield from child.walk()


class SceneRecorder:
    """A meshcat window that records the scene tree in memory, and optionally forwards to another.

    Args:
        forward: a live window (a server's) that also gets every command; None to only record.
    """

    def __init__(self, forward: Window | None = None) -> None:
        self.forward = forward
        self._root = _Node()
        self._animation: bytes | None = None
        self._object_paths: list[str] = []

    def send(self, command: Any) -> None:
        """Record one command as meshcat's server would, then forward it."""
        import umsgpack

        data = command.lower()
        kind = data["type"]
        packed = umsgpack.packb(data)
        path = [name for name in data.get("path", "").split("/") if name]
        if kind == "set_object":
            node = self._root.find(path)
            node.object, node.properties = packed, []
            self._object_paths.append("/" + "/".join(path))
        elif kind == "set_transform":
            self._root.find(path).transform = packed
        elif kind == "set_property":
            self._root.find(path).properties.append(packed)
        elif kind == "set_animation":
            self._animation = packed
        elif kind == "delete":
            self._delete(path)
        if self.forward is not None:
            self.forward.send(command)

    def _delete(self, path: list[str]) -> None:
        if not path:
            self._root = _Node()
            self._animation = None
            return
        parent = self._root.find(path[:-1])
        parent.pop(path[-1], None)

    def commands(self) -> list[bytes]:
        """The packed commands that rebuild the scene, in tree order, the animation last."""
        out: list[bytes] = []
        for node in self._root.walk():
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
        if self._animation is not None:
            out.append(self._animation)
        return out

    def object_paths(self) -> list[str]:
        """Paths of the nodes that hold an object, in the order they were set (deleted ones dropped)."""
        alive = []
        for path in dict.fromkeys(self._object_paths):
            node: _Node | None = self._root
            for name in [part for part in path.split("/") if part]:
                node = node.get(name) if node is not None else None
            if node is not None and node.object is not None:
                alive.append(path)
        return alive
