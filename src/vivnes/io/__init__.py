"""vivnes' files and logs, the bottom layer every other package may use: atomic writes
(:mod:`~vivnes.io.atomic`), Parquet tables that carry a digest checked on every read
(:mod:`~vivnes.io.parquet`), the Markdown, CSV and text writers (:mod:`~vivnes.io.text`),
and the per-job logs (:mod:`~vivnes.io.logs`).  No numba, no scipy."""
from vivnes.io.atomic import atomic_path, remove_stale_temps
from vivnes.io.parquet import (
    DIGEST_KEY,
    CorruptFileError,
    UndigestedFileError,
    check_parquet,
    corrupt_parquet_files,
    read_curves,
    read_metadata,
    read_parquet,
    verified_bytes,
    write_parquet,
)
from vivnes.io.text import markdown_table, write_csv, write_text

__all__ = ["DIGEST_KEY", "CorruptFileError", "UndigestedFileError", "atomic_path", "check_parquet",
           "corrupt_parquet_files", "markdown_table", "read_curves", "read_metadata", "read_parquet",
           "remove_stale_temps", "verified_bytes", "write_csv", "write_parquet", "write_text"]
