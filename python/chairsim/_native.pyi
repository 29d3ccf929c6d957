"""Type stubs of the native module (python/src/lib.rs)."""

from collections.abc import Callable
from typing import Any

class InputError(ValueError): ...
class ChairsimError(RuntimeError): ...

def params_json(model: str) -> str: ...
def outputs_json(model: str) -> str: ...
def simulate(
    study: str | None, model: str, sets: list[str], trace_every: int
) -> tuple[str, list[str], tuple[list[str], list[list[float]]] | None]: ...
def run(
    study: str | None,
    model: str,
    sets: list[str],
    design: tuple[str, bytes] | None,
    samples: int | None,
    seed: int | None,
    backend: str,
    precision: str,
    threads: int | None,
    out_dir: str,
    format: str,
    progress: Callable[[int, int], Any] | None,
) -> tuple[str | None, str, list[str]]: ...
