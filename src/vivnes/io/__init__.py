"""vivnes' files and logs, the bottom layer every other package may use: atomic writes
(:mod:`~vivnes.io.atomic`), Parquet tables that carry a digest checked on every read
(:mod:`~vivnes.io.parquet`), the Markdown, CSV and text writers (:mod:`~vivnes.io.text`),
and the per-job logs (:mod:`~vivnes.io.logs`).  No numba, no scipy."""
from vivnes.io.atomic import atomic_path, remove_stale_temps
from vivnes.io.parquet import (
    DIGEST_KEY,
    PATH_KEY,
    CorruptFileError,
    UndigestedFileError,
    check_parquet,
    corrupt_parquet_files,
    read_curves,
    read_metadata,
    read_parquet,
    results_path,
    verified_bytes,
    write_parquet,
)
from vivnes.io.text import (
    corrupt_csv_files,
    csv_digest_path,
    markdown_table,
    read_csv,
    verified_csv_bytes,
    write_csv,
    write_text,
)

__all__ = ["DIGEST_KEY", "PATH_KEY", "CorruptFileError", "UndigestedFileError", "atomic_path",
           "check_parquet", "corrupt_csv_files", "corrupt_parquet_files", "csv_digest_path",
           "markdown_table", "read_csv", "read_curves", "read_metadata", "read_parquet",
           "remove_stale_temps", "results_path", "verified_bytes", "verified_csv_bytes", "write_csv",
           "write_parquet", "write_text"]
