"""A result file read under another name than it was written as is refused (issue 38, item
5): ``fig02.parquet`` <-> ``fig03.parquet``, both with valid digests, gave a ``fig02.pdf``
with Fig 3's design."""
import os
import shutil

import pandas as pd
import pytest

from vivnes.io import (CorruptFileError, check_parquet, corrupt_parquet_files, read_metadata, read_parquet,
                       results_path, write_parquet)


def _two(tmp_path):
    d = tmp_path / "work" / "results" / "data" / "regimes"
    for fig, U in (("fig02", 1.3), ("fig03", 1.4)):
        write_parquet(pd.DataFrame({"tau": [0.0, 0.1]}), d / f"{fig}.parquet", metadata={"U": U})
    return d


def test_the_path_under_results_is_what_a_file_knows_of_its_name(tmp_path):
    assert results_path(tmp_path / "w" / "results" / "data" / "x.parquet") == "results/data/x.parquet"
    assert results_path(tmp_path / "x.parquet") is None


def test_swapped_files_are_refused_naming_them(tmp_path):
    d = _two(tmp_path)
    assert read_metadata(d / "fig02.parquet") == {"U": 1.3}  # the metadata is as written
    os.replace(d / "fig02.parquet", d / "tmp")
    os.replace(d / "fig03.parquet", d / "fig02.parquet")
    os.replace(d / "tmp", d / "fig03.parquet")
    with pytest.raises(CorruptFileError, match=r"fig02.parquet: was written as results/data/regimes/fig03"):
        read_parquet(d / "fig02.parquet")
    with pytest.raises(CorruptFileError, match="swapped, or one renamed"):
        read_metadata(d / "fig03.parquet")
    assert "was written as" in check_parquet(d / "fig02.parquet")
    assert len(corrupt_parquet_files(tmp_path / "work" / "results")) == 2  # before any job


def test_a_copied_tree_or_a_file_outside_results_still_reads(tmp_path):
    d = _two(tmp_path)
    shutil.copytree(tmp_path / "work", tmp_path / "elsewhere")
    copied = tmp_path / "elsewhere" / "results" / "data" / "regimes" / "fig02.parquet"
    assert read_metadata(copied) == {"U": 1.3}
    shutil.copy(d / "fig02.parquet", tmp_path / "mine.parquet")  # a user's copy to look at
    assert read_metadata(tmp_path / "mine.parquet") == {"U": 1.3}
