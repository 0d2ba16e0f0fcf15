"""Rig stages as Python objects whose parameters are properties.

Generic over the deformer types: a stage's fields are read from its canonical JSON
(``serialize_stage``) and every assignment goes through the rig parser (``set_parameter``),
so a bad value gets exactly the message the same value in a rig file gets, and fields added to
the rig format appear here without any change.
"""

import json
import numbers
from typing import Any, Iterator, List

import numpy as np

from ._errors import InputError


def _json_value(value: Any) -> str:
    """JSON text of a Python value (numpy arrays and scalars included), numbers round-trip."""

    def default(v: Any) -> Any:
        if isinstance(v, np.ndarray):
            return v.tolist()
        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, (_Object, _List)):
            return v.to_python()
        raise TypeError(f"cannot store a {type(v).__name__} in a rig")

    return json.dumps(value, default=default, allow_nan=False)


def _is_numeric_list(value: Any) -> bool:
    if not isinstance(value, list) or not value:
        return False
    for v in value:
        if isinstance(v, list):
            if not _is_numeric_list(v):
                return False
        elif not isinstance(v, numbers.Number) or isinstance(v, bool):
            return False
    return True


def _join(path: str, key: Any) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


class _Node:
    """A place inside a stage's JSON object (``path`` relative to the stage)."""

    __slots__ = ("_rig", "_index", "_path")

    def __init__(self, rig: Any, index: int, path: str) -> None:
        object.__setattr__(self, "_rig", rig)
        object.__setattr__(self, "_index", index)
        object.__setattr__(self, "_path", path)

    def _value(self) -> Any:
        value = json.loads(self._rig._stage_json(self._index))
        for step in _split(self._path):
            value = value[step]
        return value

    def _wrap(self, key: Any, value: Any) -> Any:
        path = _join(self._path, key)
        if isinstance(value, dict):
            return _Object(self._rig, self._index, path)
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            return _List(self._rig, self._index, path)
        if _is_numeric_list(value):
            try:
                return np.array(value, dtype=np.float64)
            except ValueError:  # ragged
                return value
        return value

    def _set(self, key: Any, value: Any) -> None:
        self._rig._set_parameter(self._index, _join(self._path, key), _json_value(value))

    def to_python(self) -> Any:
        """The value as plain Python (dicts, lists, numbers, strings), a snapshot."""
        return self._value()


def _split(path: str) -> List[Any]:
    steps: List[Any] = []
    for part in path.split(".") if path else []:
        name, _, rest = part.partition("[")
        if name:
            steps.append(name)
        while rest:
            number, _, rest = rest.partition("]")
            steps.append(int(number))
            rest = rest[1:] if rest.startswith("[") else rest
    return steps


class _Object(_Node):
    """A JSON object of a stage (a wire, a curve...): its fields are attributes."""

    __slots__ = ()

    def _fields(self) -> dict:
        return self._value()

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        fields = self._fields()
        if name not in fields:
            where = _join(self._path, name)
            raise AttributeError(
                f"{where!r} is not in the stage's canonical form: unknown, or at its default "
                "(defaults are omitted; docs/rig-format.md lists them)")
        return self._wrap(name, fields[name])

    def __setattr__(self, name: str, value: Any) -> None:
        if name.startswith("_"):
            raise AttributeError(f"cannot set {name}")
        self._set(name, value)

    def __getitem__(self, name: str) -> Any:
        try:
            return self.__getattr__(name)
        except AttributeError as e:
            raise KeyError(name) from e

    def __setitem__(self, name: str, value: Any) -> None:
        self._set(name, value)

    def __contains__(self, name: str) -> bool:
        return name in self._fields()

    def field_names(self) -> List[str]:
        """The fields present in the canonical form (fields at their defaults are omitted).
        ``obj["field"]`` reads a field whose name is also a method name."""
        return list(self._fields().keys())

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self._fields().keys()))

    def __repr__(self) -> str:
        return f"<warpkit {self._path or 'stage'}: {json.dumps(self._fields())[:200]}>"


class _List(_Node):
    """A JSON list of objects of a stage (``wires``, ``keys``...)."""

    __slots__ = ()

    def __len__(self) -> int:
        return len(self._value())

    def __getitem__(self, i: int) -> Any:
        items = self._value()
        if not isinstance(i, int):
            raise TypeError(f"{self._path}: index must be an int, got {type(i).__name__}")
        if i < 0:
            i += len(items)
        if not 0 <= i < len(items):
            raise IndexError(f"{self._path}[{i}]: out of range ({len(items)} elements)")
        return self._wrap(i, items[i])

    def __setitem__(self, i: int, value: Any) -> None:
        n = len(self)
        self._set(i + n if i < 0 else i, value)

    def __iter__(self) -> Iterator[Any]:
        return (self[i] for i in range(len(self)))

    def __repr__(self) -> str:
        return f"<warpkit {self._path}: {len(self)} elements>"


class Stage(_Object):
    """One stage of a rig (``rig[i]`` or ``rig["name"]``).

    Its rig fields are attributes, read from the stage's canonical JSON and written through the
    rig parser: ``rig["twist"].rate = 2.0``, ``rig["w"].wires[0].radius = 0.2``. A value that
    the parser refuses raises InputError with the rig file's message and changes nothing.
    Lists of numbers read as numpy arrays (copies: assign the whole array back to change it).
    In a single-wire stage the wire's fields are also stage attributes (``rig["w"].radius``).
    """

    __slots__ = ()

    def __init__(self, rig: Any, index: int) -> None:
        super().__init__(rig, index, "")

    @property
    def index(self) -> int:
        """The stage's index in the rig (``deformers[index]`` in the rig file)."""
        return self._index

    @property
    def type(self) -> str:
        """The deformer type: "twist", "wires", "lattice", ..."""
        return self._rig._stage_type(self._index)

    @property
    def name(self) -> str:
        """The stage's name ("" when unnamed); settable (unique within the rig)."""
        return self._rig._stage_name(self._index)

    @property
    def enabled(self) -> bool:
        """False mutes the stage (skipped everywhere); settable."""
        return bool(self._fields().get("enabled", True))

    def _single_wire(self, fields: dict) -> Any:
        wires = fields.get("wires")
        if self.type == "wires" and isinstance(wires, list) and len(wires) == 1:
            return wires[0]
        return None

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        fields = self._fields()
        if name not in fields:
            wire = self._single_wire(fields)
            if wire is not None and name in wire:
                return _Object(self._rig, self._index, "wires[0]")._wrap(name, wire[name])
        return super().__getattr__(name)

    def __setattr__(self, name: str, value: Any) -> None:
        if name in ("type", "index"):
            raise AttributeError(f"cannot set {name}")
        fields = self._fields()
        wire = None if name in fields else self._single_wire(fields)
        if wire is None:
            self._set(name, value)
            return
        if name in wire:
            _Object(self._rig, self._index, "wires[0]")._set(name, value)
            return
        try:  # a stage field at its default, or else a wire field at its default
            self._set(name, value)
        except InputError as stage_error:
            if stage_error.reason != "unknown field":
                raise
            try:
                _Object(self._rig, self._index, "wires[0]")._set(name, value)
            except InputError:
                raise stage_error from None

    def set_deformed(self, wire: int, points: Any) -> None:
        """Sets wire ``wire``'s deformed control points: ``points`` (K, 3), as many as its
        reference has (the rig field ``wires[wire].deformed.points``). A binding made before
        stays valid: the next ``Binding.deform()`` shows the change without rebinding."""
        pts = np.asarray(points)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ValueError(f"points: expected a (K, 3) array, got shape {pts.shape}")
        if not np.issubdtype(pts.dtype, np.number):
            raise TypeError(f"points: expected numbers, got dtype {pts.dtype}")
        self._set(f"wires[{int(wire)}].deformed.points", pts.astype(np.float64))

    def to_json(self) -> str:
        """The stage's canonical JSON object, as the rig writer writes it."""
        return self._rig._stage_json(self._index)

    def __repr__(self) -> str:
        return f"<warpkit stage {self._index} ({self.type}): {self.to_json()[:200]}>"
