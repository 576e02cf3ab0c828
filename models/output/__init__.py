"""Files and folders the commands write.

========= ============================================================
module    holds
========= ============================================================
safe_io   atomic writes, output folders with a manifest, folder locks, strict JSON
========= ============================================================
"""
