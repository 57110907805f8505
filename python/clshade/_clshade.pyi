"""Type stub of clshade's compiled module (python/clshade_py.cpp, python/py_scene.cpp)."""
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, overload

import numpy as np
import numpy.typing as npt

Vec3 = Tuple[float, float, float]
Vec4 = Tuple[float, float, float, float]
Colour = Sequence[float]  # RGB or RGBA
Frame = Dict[str, Any]  # output name -> numpy array; pixels_covered, triangles_in -> int; stage_ms

class InputError(ValueError): ...
class DeviceError(RuntimeError): ...
class Warning(UserWarning): ...

class Camera:
    eye: Vec3
    target: Vec3
    up: Vec3
    fovy: float
    near: float
    far: float
    def __init__(self, eye: Sequence[float] = ..., target: Sequence[float] = ..., up: Sequence[float] = ...,
                 fovy: float = ..., near: float = ..., far: float = ...) -> None: ...

class Light:
    position: Vec4
    ambient: Vec4
    diffuse: Vec4
    specular: Vec4
    attenuation: Vec3
    spot_direction: Vec3
    spot_cutoff: float
    spot_exponent: float
    @property
    def space(self) -> str: ...
    def __init__(self, position: Sequence[float] = ..., ambient: Colour = ..., diffuse: Colour = ...,
                 specular: Colour = ..., attenuation: Sequence[float] = ..., spot_direction: Sequence[float] = ...,
                 spot_cutoff: float = ..., spot_exponent: float = ..., space: str = ...) -> None: ...

class Material:
    emission: Vec4
    ambient: Vec4
    diffuse: Vec4
    specular: Vec4
    shininess: float
    base_colour: Vec4
    metallic: float
    roughness: float
    occlusion_strength: float
    model: str
    def __init__(self, emission: Colour = ..., ambient: Colour = ..., diffuse: Colour = ..., specular: Colour = ...,
                 shininess: float = ..., base_colour: Colour = ..., metallic: float = ..., roughness: float = ...,
                 occlusion_strength: float = ..., alpha: Optional[float] = ..., model: str = ...) -> None: ...

class Scene:
    width: int
    height: int
    samples: int
    shading: str
    camera: Camera
    background: Vec4
    cull: str
    ambient: Vec4
    local_viewer: bool
    two_side: bool
    def __init__(self) -> None: ...
    @staticmethod
    def load(path: str, asset_root: str = ...) -> Scene: ...
    @staticmethod
    def model(path: str, up: str = ..., normals: str = ..., asset_root: str = ...) -> Scene: ...
    @property
    def lights(self) -> List[Light]: ...
    @overload
    def add_light(self, light: Light) -> None: ...
    @overload
    def add_light(self, position: Sequence[float], **fields: Any) -> None: ...
    def add_mesh(self, positions: npt.ArrayLike, triangles: npt.ArrayLike, normals: Optional[npt.ArrayLike] = ...,
                 diffuse: Colour = ..., specular: Colour = ..., shininess: float = ...,
                 transform: Optional[npt.ArrayLike] = ..., colours: Optional[npt.ArrayLike] = ...,
                 material: Optional[Material] = ..., shading: str = ..., translate: Optional[Sequence[float]] = ...,
                 rotate: Optional[Sequence[float]] = ..., scale: Optional[Sequence[float]] = ...,
                 uvs: Optional[npt.ArrayLike] = ..., texture: Optional[npt.ArrayLike] = ...,
                 texture_wrap: str = ...) -> None: ...
    def bounds(self) -> Tuple[Vec3, Vec3, float]: ...
    def frame(self, azimuth: float = ..., elevation: float = ..., fovy: float = ...) -> Camera: ...

class PendingFrames:
    def result(self) -> List[Frame]: ...

class Renderer:
    def __init__(self, device: str = ..., outputs: List[str] = ..., texture_memory: int = ...) -> None: ...
    @property
    def device(self) -> str: ...
    def upload(self, scene: Scene) -> None: ...
    def render(self, camera: Optional[Camera] = ...) -> Frame: ...
    def render_batch(self, cameras: List[Camera],
                     object_transforms: Optional[Sequence[Optional[Sequence[npt.ArrayLike]]]] = ...) -> List[Frame]: ...
    def render_async(self, cameras: List[Camera],
                     object_transforms: Optional[Sequence[Optional[Sequence[npt.ArrayLike]]]] = ...) -> PendingFrames: ...
    def render_into(self, cameras: List[Camera], targets: List[Dict[str, npt.NDArray[Any]]],
                    object_transforms: Optional[Sequence[Optional[Sequence[npt.ArrayLike]]]] = ...) -> List[Frame]: ...

def orbit_cameras(camera: Camera, n: int, degrees: float = ...) -> List[Camera]: ...
def read_image(path: str) -> npt.NDArray[np.float32]: ...
def write_image(path: str, image: npt.ArrayLike) -> None: ...
def version() -> str: ...
def run_batch(jobs: str, output_dir: str, devices: List[str] = ..., force: bool = ..., shard: int = ...,
              shards: int = ..., views_per_call: int = ..., strict: bool = ...,
              progress: Optional[Callable[[int, int, float], object]] = ...) -> Dict[str, Any]: ...
