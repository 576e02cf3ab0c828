"""Keep numba's on-disk cache honest.

numba's ``cache=True`` checks only the source file of the compiled function; the laws
that the kernels inline from other modules (``register_jitable``) are not tracked, so an
edited law would silently keep its old compiled form.  :func:`invalidate_stale_cache`
removes a module's cached machine code when any of its dependencies' sources changed.
"""

from __future__ import annotations

import hashlib
from pathlib import Path


def invalidate_stale_cache(module_file: str, dependencies: list[str]) -> None:
    """Remove the cached machine code of a module when its source or a dependency's changed.

    A SHA-256 of the module's and its dependencies' sources is kept beside numba's cache files
    (``__pycache__/<module>.deps-sha256``); when it differs, the module's ``.nbi``/``.nbc`` files are
    deleted and the new digest is written.  A read-only checkout is left alone (numba then compiles in
    memory).

    Parameters
    ----------
    module_file : str
        Source file of the module whose compiled functions are cached.
    dependencies : list of str
        Source files of the modules it inlines (``register_jitable`` laws).
    """
    src = Path(module_file)
    digest = hashlib.sha256()
    for dep in [module_file, *dependencies]:
        digest.update(Path(dep).read_bytes())
    cache_dir = src.parent / "__pycache__"
    stamp = cache_dir / f"{src.stem}.deps-sha256"
    new = digest.hexdigest()
    try:
        if stamp.read_text() == new:
            return
    except OSError:
        pass
    try:
        for f in cache_dir.glob(f"{src.stem}.*.nb[ic]"):
            f.unlink(missing_ok=True)
        cache_dir.mkdir(exist_ok=True)
        stamp.write_text(new)
    except OSError:  # read-only checkout: numba then compiles in memory
        pass
