"""The viewer's optional backend, meshcat: imported only when a viewer is made, with an install hint.

``import wmm`` never imports meshcat; every function of :mod:`wmm.viz` that needs it
calls :func:`import_meshcat` first, which turns a missing package into a
:class:`MeshcatNotFound` that says what to install.
"""

from __future__ import annotations

from types import ModuleType

from wmm.exceptions import WmmError

INSTALL_HINT = "pip install meshcat"


class ViewerError(WmmError):
    """A viewer that cannot be built or served: a port in use, a server that did not answer."""


class MeshcatNotFound(ViewerError, ImportError):
    """meshcat, the viewer's backend, cannot be imported; the message says what to install.

    Attributes:
        missing: the module that failed to import (``meshcat`` or one of its dependencies).
    """

    def __init__(self, missing: str) -> None:
        self.missing = missing
        super().__init__(f"the viewer needs meshcat, and {missing!r} cannot be imported: {INSTALL_HINT}")


def import_meshcat() -> ModuleType:
    """Import meshcat (with its geometry, animation and command modules) and return it.

    Raises:
        MeshcatNotFound: meshcat or one of its dependencies is not installed.
    """
    try:
        import meshcat
        import meshcat.animation
        import meshcat.commands
        import meshcat.geometry
        import umsgpack  # noqa: F401  # meshcat's message packer
    except ImportError as error:
        raise MeshcatNotFound(error.name or "meshcat") from None
    return meshcat
