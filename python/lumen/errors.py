"""lumen's exceptions."""


class LumenError(Exception):
    """An error from lumen. Raised as itself for lumen's own faults (a bug: please report
    it with the input)."""


class MeshError(LumenError, ValueError):
    """Bad input: a file that cannot be read, a mesh or volume lumen cannot use, an option
    out of range. The message names what and where (line, byte offset, face, voxel)."""
