"""A-buffer collision detection of triangle meshes on OpenGL 4.5.

The extension abcd._abcd does the work; this layer gives it inspectable,
typed signatures (pybind11's functions have none) and the call forms a
Python user expects and C++ does not have: a mesh as one object (abcd.Mesh,
or anything with .vertices and .faces, such as a trimesh.Trimesh), poses
left out (the identity), filter masks of either sign.
"""
from __future__ import annotations

import operator
import os
from typing import Any, Callable, List, Optional, Protocol, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from . import _abcd
from ._abcd import (Error, Frame, InputError, Mesh, ObjectResult, ObjectVolume, Options, Result, VolumeOptions,
                    VolumeResult, Wrench)

# The project's version (CMakeLists.txt's project()); stubgen leaves dunders
# out of the extension's stub, hence the annotation here.
__version__: str = _abcd.__version__  # type: ignore[attr-defined]

__all__ = [
    "Context", "Detector", "Error", "Frame", "InputError", "Mesh", "MeshLike", "ObjectResult", "ObjectVolume",
    "Options",
    "PoseLike", "Result", "VolumeOptions", "VolumeResult", "World", "Wrench", "load_mesh", "validate", "write_png",
    "__version__",
]


class MeshLike(Protocol):
    """A mesh as one object: abcd.Mesh, a trimesh.Trimesh, or any object with these two."""

    @property
    def vertices(self) -> npt.ArrayLike: ...

    @property
    def faces(self) -> npt.ArrayLike: ...


# A 4x4 math matrix, pose[row][col], translation in the last column; None is
# the identity.
PoseLike = Optional[npt.ArrayLike]
# Called by World.collide with each colliding object pair (a <= b) and its
# result; False stops the frame, True or None goes on.
ContactCallback = Callable[[int, int, Result], Optional[bool]]
# A picture: (height, width, 4) RGBA, rows top first.
Image = npt.NDArray[np.uint8]


def _is_mesh(value: object) -> bool:
    return not isinstance(value, np.ndarray) and hasattr(value, "vertices") and hasattr(value, "faces")


def _is_vertices(value: object) -> bool:
    """Rows of three, as vertices are and a pose (4x4 or None) never is."""
    try:
        shape = np.shape(value)  # type: ignore[arg-type]
    except (ValueError, TypeError):  # a ragged list: not a pose either, left for the module to name
        return True
    return len(shape) == 2 and shape[1] == 3


class _Arguments:
    """The positional arguments of one call, taken in order, with errors
    that name the function and the argument as Python's own do."""

    def __init__(self, function: str, args: Sequence[Any]) -> None:
        self.function = function
        self.args = list(args)

    def mesh(self, vertices: str, triangles: str) -> Tuple[Any, Any]:
        if not self.args:
            raise TypeError(f"{self.function}(): missing argument '{vertices}' (a mesh, or vertices and triangles)")
        first = self.args.pop(0)
        if _is_mesh(first):
            return first.vertices, first.faces
        if not self.args:
            raise TypeError(f"{self.function}(): missing argument '{triangles}' after '{vertices}' "
                            f"(or pass one mesh object with .vertices and .faces)")
        return first, self.args.pop(0)

    def next_is_pose(self) -> bool:
        return bool(self.args) and not _is_mesh(self.args[0]) and not _is_vertices(self.args[0])

    def value(self, name: str, keyword: Any, default: Any = None) -> Any:
        """The next positional argument as `name`, else the keyword's value."""
        if not self.args:
            return keyword
        if keyword is not default:
            raise TypeError(f"{self.function}(): got multiple values for argument '{name}'")
        return self.args.pop(0)

    def done(self) -> None:
        if self.args:
            raise TypeError(f"{self.function}(): {len(self.args)} positional argument(s) too many")


def _pair(function: str, args: Sequence[Any], pose_a: Any, pose_b: Any) -> Tuple[Any, Any, Any, Any, Any, Any]:
    """Two meshes and their poses, as collide() and draw() take them: (va, ta, pa, vb, tb, pb)."""
    a = _Arguments(function, args)
    va, ta = a.mesh("vertices_a", "triangles_a")
    pa = a.value("pose_a", pose_a) if a.next_is_pose() else pose_a
    vb, tb = a.mesh("vertices_b", "triangles_b")
    pb = a.value("pose_b", pose_b)
    a.done()
    return va, ta, pa, vb, tb, pb


def _single(function: str, args: Sequence[Any], pose: Any) -> Tuple[Any, Any, Any]:
    """One mesh and its pose, as collide_self() and draw_self() take them: (v, t, p)."""
    a = _Arguments(function, args)
    v, t = a.mesh("vertices", "triangles")
    p = a.value("pose", pose)
    a.done()
    return v, t, p


def _u32(value: int, function: str, name: str) -> int:
    """A 32-bit mask: negative ints are their two's complement (~2 is 0xFFFFFFFD)."""
    try:
        number = operator.index(value)
    except TypeError:
        raise TypeError(f"{function}(): argument '{name}' must be an int, got {type(value).__name__}") from None
    if not -(2**31) <= number < 2**32:
        raise InputError(f"{function}(): argument '{name}' = {number} does not fit in 32 bits "
                         f"(-2**31 .. 2**32 - 1; negative values are two's complement)")
    return number & 0xFFFFFFFF


class Context(_abcd.Context):
    """A headless OpenGL 4.5 context (EGL), current on the thread that creates it: use the Detectors and
    Worlds made on it from that thread only."""

    def __init__(self, platform: str = "auto", device: int = -1, debug: Optional[bool] = None,
                 renderer_threads: int = -1) -> None:
        super().__init__(platform, device, debug, renderer_threads)


class Detector(_abcd.Detector):
    """Collision queries on a Context (use it on the Context's thread)."""

    def __init__(self, context: Context) -> None:
        super().__init__(context)
        self._context = context  # what draw() renders on

    @overload
    def collide(self, a: MeshLike, b: MeshLike, /, *, pose_a: PoseLike = None, pose_b: PoseLike = None,
                options: Optional[Options] = None, **option_values: Any) -> Result: ...

    @overload
    def collide(self, a: MeshLike, pose_a: PoseLike, b: MeshLike, pose_b: PoseLike = None, /, *,
                options: Optional[Options] = None, **option_values: Any) -> Result: ...

    @overload
    def collide(self, vertices_a: npt.ArrayLike, triangles_a: npt.ArrayLike, vertices_b: npt.ArrayLike,
                triangles_b: npt.ArrayLike, /, *, pose_a: PoseLike = None, pose_b: PoseLike = None,
                options: Optional[Options] = None, **option_values: Any) -> Result: ...

    @overload
    def collide(self, vertices_a: npt.ArrayLike, triangles_a: npt.ArrayLike, pose_a: PoseLike,
                vertices_b: npt.ArrayLike, triangles_b: npt.ArrayLike, pose_b: PoseLike = None, /, *,
                options: Optional[Options] = None, **option_values: Any) -> Result: ...

    def collide(self, *meshes_and_poses: Union[MeshLike, npt.ArrayLike, None], pose_a: PoseLike = None,
                pose_b: PoseLike = None, options: Optional[Options] = None, **option_values: Any) -> Result:
        """Colliding triangle pairs of mesh A posed by pose_a against mesh B posed by pose_b.

        Each mesh is one object (abcd.Mesh, anything with .vertices and .faces) or two arrays, vertices
        (n, 3) real numbers and triangles (m, 3) integer indices; each pose, positional after its mesh or
        by keyword, a 4x4 array (a row-major math matrix) or None (the identity). Keyword options override
        `options` (abcd.Options).
        """
        va, ta, pa, vb, tb, pb = _pair("collide", meshes_and_poses, pose_a, pose_b)
        return super().collide(va, ta, pa, vb, tb, pb, options, **option_values)

    @overload
    def intersection_volume(self, a: MeshLike, b: MeshLike, /, *, pose_a: PoseLike = None, pose_b: PoseLike = None,
                            options: Optional[VolumeOptions] = None, **option_values: Any) -> VolumeResult: ...

    @overload
    def intersection_volume(self, a: MeshLike, pose_a: PoseLike, b: MeshLike, pose_b: PoseLike = None, /, *,
                            options: Optional[VolumeOptions] = None, **option_values: Any) -> VolumeResult: ...

    @overload
    def intersection_volume(self, vertices_a: npt.ArrayLike, triangles_a: npt.ArrayLike, vertices_b: npt.ArrayLike,
                            triangles_b: npt.ArrayLike, /, *, pose_a: PoseLike = None, pose_b: PoseLike = None,
                            options: Optional[VolumeOptions] = None, **option_values: Any) -> VolumeResult: ...

    @overload
    def intersection_volume(self, vertices_a: npt.ArrayLike, triangles_a: npt.ArrayLike, pose_a: PoseLike,
                            vertices_b: npt.ArrayLike, triangles_b: npt.ArrayLike, pose_b: PoseLike = None, /, *,
                            options: Optional[VolumeOptions] = None, **option_values: Any) -> VolumeResult: ...

    def intersection_volume(self, *meshes_and_poses: Union[MeshLike, npt.ArrayLike, None], pose_a: PoseLike = None,
                            pose_b: PoseLike = None, options: Optional[VolumeOptions] = None,
                            **option_values: Any) -> VolumeResult:
        """The volume of A ∩ B for closed, consistently oriented meshes A and B as posed: the estimate
        (.volume), a bracket (.lower, .upper) that holds the exact volume, d volume / d position of every
        vertex (.gradient_a, .gradient_b, (n, 3) float64, world coordinates), each mesh's net force and
        torque (.wrench_a, .wrench_b), .roi and .stats. Meshes and poses as collide() takes them; keyword
        options override `options` (abcd.VolumeOptions). An open mesh raises abcd.InputError naming an edge.
        """
        va, ta, pa, vb, tb, pb = _pair("intersection_volume", meshes_and_poses, pose_a, pose_b)
        return super().intersection_volume(va, ta, pa, vb, tb, pb, options, **option_values)

    @overload
    def collide_self(self, mesh: MeshLike, /, pose: PoseLike = None, *, options: Optional[Options] = None,
                     **option_values: Any) -> Result: ...

    @overload
    def collide_self(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike, /, pose: PoseLike = None, *,
                     options: Optional[Options] = None, **option_values: Any) -> Result: ...

    def collide_self(self, *mesh_and_pose: Union[MeshLike, npt.ArrayLike, None], pose: PoseLike = None,
                     options: Optional[Options] = None, **option_values: Any) -> Result:
        """Intersecting pairs (a < b) of triangles of one mesh that share no vertex index."""
        v, t, p = _single("collide_self", mesh_and_pose, pose)
        return super().collide_self(v, t, p, options, **option_values)

    def draw(self, result: Result, *meshes_and_poses: Union[MeshLike, npt.ArrayLike, None], pose_a: PoseLike = None,
             pose_b: PoseLike = None, azimuth: Optional[float] = None, elevation: Optional[float] = None,
             width: int = 800, height: int = 600, frame_contact: bool = True) -> Image:
        """A picture of `result`, a collide() of the meshes and poses that follow it (as collide takes them):
        A and B shaded, the colliding triangles highlighted, the segments drawn. The camera's azimuth and
        elevation in degrees (both None: the view that shows the most contact), the size in pixels.
        Returns a (height, width, 4) uint8 RGBA array, rows top first (write_png writes it)."""
        va, ta, pa, vb, tb, pb = _pair("draw", meshes_and_poses, pose_a, pose_b)
        image: Image = _abcd.draw(self._context, va, ta, pa, vb, tb, pb, result, azimuth, elevation, width, height,
                                  frame_contact)
        return image

    def draw_self(self, result: Result, *mesh_and_pose: Union[MeshLike, npt.ArrayLike, None],
                  pose: PoseLike = None, azimuth: Optional[float] = None, elevation: Optional[float] = None,
                  width: int = 800, height: int = 600, frame_contact: bool = True) -> Image:
        """A picture of `result`, a collide_self() of the mesh and pose that follow it; as draw()."""
        v, t, p = _single("draw_self", mesh_and_pose, pose)
        image: Image = _abcd.draw_self(self._context, v, t, p, result, azimuth, elevation, width, height,
                                       frame_contact)
        return image


class World(_abcd.World):
    """Many posed objects collided once a frame; use it on the Context's thread."""

    def __init__(self, context: Context) -> None:
        super().__init__(context)

    def _add(self, function: str, args: Sequence[Any], pose: Any, self_collision: Any) -> int:
        a = _Arguments(function, args)
        v, t = a.mesh("vertices", "triangles")
        p = a.value("pose", pose)
        s = a.value("self_collision", self_collision, False)
        a.done()
        add = super().add if function == "add" else super().add_view
        return add(v, t, p, s)

    @overload
    def add(self, mesh: MeshLike, /, pose: PoseLike = None, self_collision: bool = False) -> int: ...

    @overload
    def add(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike, /, pose: PoseLike = None,
            self_collision: bool = False) -> int: ...

    def add(self, *mesh_and_pose: Union[MeshLike, npt.ArrayLike, bool, None], pose: PoseLike = None,
            self_collision: bool = False) -> int:
        """Adds an object, its mesh (one object, or vertices and triangles) copied in; returns its id."""
        return self._add("add", mesh_and_pose, pose, self_collision)

    @overload
    def add_view(self, mesh: MeshLike, /, pose: PoseLike = None, self_collision: bool = False) -> int: ...

    @overload
    def add_view(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike, /, pose: PoseLike = None,
                 self_collision: bool = False) -> int: ...

    def add_view(self, *mesh_and_pose: Union[MeshLike, npt.ArrayLike, bool, None], pose: PoseLike = None,
                 self_collision: bool = False) -> int:
        """Adds an object read in place from the arrays at every collide() (kept referenced by the world):
        writing into them deforms it. Arrays it cannot read in place (a list, int64 indices, a byte-swapped
        or reversed array) are refused: add() copies those."""
        return self._add("add_view", mesh_and_pose, pose, self_collision)

    @overload
    def set_view(self, id: int, mesh: MeshLike, /) -> None: ...

    @overload
    def set_view(self, id: int, vertices: npt.ArrayLike, triangles: npt.ArrayLike, /) -> None: ...

    def set_view(self, id: int, *mesh: Union[MeshLike, npt.ArrayLike]) -> None:
        """Points the object at other arrays, read in place as add_view reads them."""
        args = _Arguments("set_view", mesh)
        v, t = args.mesh("vertices", "triangles")
        args.done()
        super().set_view(id, v, t)

    def remove(self, id: int) -> None:
        super().remove(id)

    def set_pose(self, id: int, pose: PoseLike) -> None:
        super().set_pose(id, pose)

    def set_positions(self, id: int, vertices: npt.ArrayLike) -> None:
        super().set_positions(id, vertices)

    def set_triangles(self, id: int, triangles: npt.ArrayLike) -> None:
        super().set_triangles(id, triangles)

    def set_self_collision(self, id: int, on: bool) -> None:
        super().set_self_collision(id, on)

    def set_filter(self, id: int, group: int = 1, mask: int = 0xFFFFFFFF) -> None:
        """Objects i and j meet only where (group_i & mask_j) and (group_j & mask_i) are non-zero. Either
        may be negative: ~2 is every group but 2."""
        super().set_filter(id, _u32(group, "set_filter", "group"), _u32(mask, "set_filter", "mask"))

    def filter(self, id: int) -> Tuple[int, int]:
        """(group, mask), both 0 .. 2**32 - 1."""
        group, mask = super().filter(id)
        return group, mask

    def set_pair_filter(self, filter: Optional[Callable[[int, int], Any]]) -> None:
        """filter(a, b) -> bool for each object pair (a < b) whose boxes overlap and whose groups meet;
        False skips it. None removes it."""
        super().set_pair_filter(filter)

    def set_user_data(self, id: int, data: Any) -> None:
        super().set_user_data(id, data)

    def user_data(self, id: int) -> Any:
        return super().user_data(id)

    def mesh(self, id: int) -> Tuple[npt.NDArray[np.floating[Any]], npt.NDArray[np.uint32]]:
        """(vertices, triangles): copies of the object's mesh as the world reads it."""
        vertices, triangles = super().mesh(id)
        return vertices, triangles

    def collide(self, options: Optional[Options] = None, callback: Optional[ContactCallback] = None,
                **option_values: Any) -> Frame:
        """One frame: every object pair whose boxes overlap and whose filters meet, and every
        self-colliding object. callback(a, b, result), where given, receives each colliding pair as its
        narrow phase ends; returning False stops the frame there (Frame.stopped). An exception it raises
        stops the frame too, and is raised here once the frame has ended."""
        return super().collide(options, callback, **option_values)

    def collide_object(self, id: int, options: Optional[Options] = None,
                       callback: Optional[ContactCallback] = None, **option_values: Any) -> Frame:
        """The part of a frame that involves object id (its pairs with every object whose box overlaps its
        own, and its self-collision if marked); callback as for collide()."""
        return super().collide_object(id, options, callback, **option_values)

    def collide_sets(self, first: Sequence[int], second: Sequence[int], options: Optional[Options] = None,
                     callback: Optional[ContactCallback] = None, **option_values: Any) -> Frame:
        """The queries between two sets of object ids: every pair with one object in each set whose boxes
        overlap and whose filters meet (each pair once), and the self-collision of a marked object in both
        sets; callback as for collide()."""
        return super().collide_sets(list(first), list(second), options, callback, **option_values)

    def intersection_volumes(self, frame: Frame, options: Optional[VolumeOptions] = None,
                             **option_values: Any) -> List[ObjectVolume]:
        """The intersection volume (as Detector.intersection_volume) of every colliding pair of distinct
        objects in `frame`, of the objects as posed now: ObjectVolume (a, b, result) in the frame's order.
        An open object that collides raises abcd.InputError naming it."""
        volumes: List[ObjectVolume] = super().intersection_volumes(frame, options, **option_values)
        return volumes

    def draw(self, frame: Frame, azimuth: Optional[float] = None, elevation: Optional[float] = None,
             width: int = 800, height: int = 600, frame_contact: bool = True) -> Image:
        """A picture of every object as posed now, `frame`'s colliding triangles highlighted and its
        segments drawn; as Detector.draw()."""
        image: Image = super().draw(frame, azimuth, elevation, width, height, frame_contact)
        return image


def write_png(image: npt.ArrayLike, path: Union[str, os.PathLike[str]]) -> None:
    """Writes a (height, width, 4) uint8 RGBA image (what draw gives) as an 8-bit RGB PNG."""
    _abcd.write_png(image, os.fspath(path))


def load_mesh(path: Union[str, os.PathLike[str]]) -> Mesh:
    """Every triangle of a mesh file assimp reads (OBJ, PLY, STL, OFF, ...), vertices welded
    and triangles of zero area kept (abcd.Mesh.report says what loading changed)."""
    return _abcd.load_mesh(path)


@overload
def validate(mesh: MeshLike, /, name: str = "mesh") -> None: ...


@overload
def validate(vertices: npt.ArrayLike, triangles: npt.ArrayLike, /, name: str = "mesh") -> None: ...


def validate(*mesh_and_name: Union[MeshLike, npt.ArrayLike, str], name: str = "mesh") -> None:
    """Raises abcd.InputError naming the first offending element of an unusable mesh."""
    args = _Arguments("validate", mesh_and_name)
    v, t = args.mesh("vertices", "triangles")
    n = args.value("name", name, "mesh")
    args.done()
    _abcd.validate(v, t, n)
