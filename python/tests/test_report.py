"""``sp.report``: the CLI's page written from Python (same data files, byte for byte),
what it returns, the GIL released while it runs, and the typed error of a bad path."""

import csv
import os
import threading

import pytest

import suspension as sp

STUDY = sp.Study.preset("thesis-rig").set("hydraulic.spool_gain", 3e-4)


def test_report_writes_the_page_and_its_data(tmp_path, cli):
    out = tmp_path / "page"
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        w = sp.report(STUDY, out=out, threads=2)
    finally:
        done.set()
        counter.join()
    # The GIL released: the counter ran during the whole run (asserted at 1e4 per
    # second, far below the millions it counts when it runs freely).
    assert ticks[0] > 1e4 * w["elapsed_s"], (ticks[0], w["elapsed_s"])

    page = out / "index.html"
    assert w["page"] == str(page) and page.is_file()
    html = page.read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    assert w["sections"] >= 7 and w["appendices"] >= 1 and w["figures"] > 0
    assert w["page_bytes"] == len(html.encode("utf-8"))
    assert w["command"].startswith(f"suspension report --out {out} --threads 2 --preset thesis-rig")

    # Every data file exists, is linked from the page and parses as CSV with a header
    # and rows of its width; the sizes add up.
    files = [os.path.basename(p) for p in w["data_files"]]
    ids = [name[: -len(".csv")] for name in files]
    assert files and ids == sorted(ids)  # in id order
    assert sum(os.path.getsize(p) for p in w["data_files"]) == w["data_bytes"]
    for p in w["data_files"]:
        name = os.path.basename(p)
        assert f'href="data/{name}"' in html, name
        with open(p, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), name

    # The summary's findings, each linking to an anchor of the page.
    assert w["findings"]
    for f in w["findings"]:
        assert set(f) == {"section", "lead", "text", "link", "label"}
        assert f'id="{f["link"]}"' in html, f

    # The CLI's report of the same study: the same data, byte for byte (the page itself
    # differs in the run's time only). The provenance table records the command line,
    # which is the CLI's equivalent of this call: the same but for the directory.
    ref = tmp_path / "cli"
    cli("report", "--out", str(ref), "--threads", "2", *STUDY.cli_args())
    assert sorted(os.listdir(ref / "data")) == sorted(files)
    for name in files:
        ours = (out / "data" / name).read_bytes()
        if name == "tab-7-provenance.csv":
            assert f"command,{w['command']}\n".encode() in ours
            ours = ours.replace(str(out).encode(), str(ref).encode())
        assert (ref / "data" / name).read_bytes() == ours, name


def test_report_single_file_has_no_data_directory(tmp_path):
    w = sp.report(None, out=str(tmp_path / "one"), single_file=True)
    assert w["data_files"] == [] and w["data_bytes"] == 0
    assert not (tmp_path / "one" / "data").exists()
    assert "data:text/csv" in (tmp_path / "one" / "index.html").read_text(encoding="utf-8")


def test_report_bad_out_raises_the_typed_error(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    for out in (blocker, blocker / "sub"):
        with pytest.raises(sp.OutputError) as e:
            sp.report(STUDY, out=out)
        assert e.value.path == str(out) and str(blocker) in str(e.value)
        assert isinstance(e.value, sp.SuspensionError) and e.value.hint
    assert blocker.read_text() == "not a directory"  # nothing written
    with pytest.raises(sp.ConfigError, match="threads"):
        sp.report(STUDY, out=tmp_path / "x", threads=0)
    assert not (tmp_path / "x").exists()
