"""Compiling an FMU's sources with the machine's C compiler and packing the FMU archive."""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from spindlekit.errors import ToolchainError, UnsupportedError

#: -ffp-contract=off keeps a * b + c two roundings, as in the native kernel, on targets with FMA.
COMPILER_OPTIONS = "-std=c99 -O3 -fPIC -ffp-contract=off -fvisibility=hidden"


def platform_folders() -> dict[str, str]:
    """``binaries/`` folder names of this machine for FMI 2.0 and 3.0."""
    machine = platform.machine().lower()
    if not sys.platform.startswith("linux"):
        raise UnsupportedError(f"fmu.export: building the binary is supported on Linux (gcc); this is "
                               f"{sys.platform}; the sources in the FMU can be built with the target's own tools")
    if machine in ("x86_64", "amd64"):
        return {"2.0": "linux64", "3.0": "x86_64-linux"}
    if machine in ("aarch64", "arm64"):
        return {"2.0": "linux-aarch64", "3.0": "aarch64-linux"}
    raise UnsupportedError(f"fmu.export: no FMI platform name for machine '{machine}'; the sources in the FMU can "
                           "be built with the target's own tools")


def compiler() -> str:
    """The C compiler: ``$CC``, else gcc, else cc."""
    for candidate in (os.environ.get("CC"), "gcc", "cc"):
        if candidate and shutil.which(candidate):
            return candidate
    raise ToolchainError("fmu.export: no C compiler found (install gcc or set CC)")


def compile_binary(sources: Path, c_files: list[str], output: Path) -> None:
    """Compile ``c_files`` of ``sources`` into the shared library ``output``."""
    output.parent.mkdir(parents=True, exist_ok=True)
    command = [compiler(), *COMPILER_OPTIONS.split(), "-shared", "-I", str(sources),
               *(str(sources / name) for name in c_files), "-o", str(output), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise ToolchainError(f"fmu.export: compiling the FMU failed:\n{' '.join(command)}\n{done.stderr}")


def pack(folder: Path, path: Path) -> None:
    """Zip the extracted FMU ``folder`` into ``path`` (forward slashes, sorted entries)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        for file in sorted(p for p in folder.rglob("*") if p.is_file()):
            archive.write(file, file.relative_to(folder).as_posix())
