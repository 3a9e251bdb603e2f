"""The assembly search: its front re-derived from its own records, the
same ranking on any number of threads, and input errors with their place."""

import pytest

import hgpp


def pareto_front(records, required):
    """The ids of the completed records meeting `required` that no other
    such record beats in success and cost (one strictly)."""
    eligible = [r for r in records if r["stopped"] == "completed" and r["success"] + 1e-12 >= required]
    return {
        a["id"]
        for a in eligible
        if not any(
            b["success"] >= a["success"] and b["cost"] <= a["cost"] and (b["success"] > a["success"] or b["cost"] < a["cost"])
            for b in eligible
        )
    }


def test_assemble_ranks_the_pareto_front_the_same_on_any_thread_count(root):
    task = root / "examples" / "assembly" / "task.ron"
    catalogue = root / "examples" / "assembly" / "catalogue.ron"
    one = hgpp.assemble(task, catalogue, seed=1, threads=1)
    two = hgpp.assemble(str(task), str(catalogue), seed=1, threads=2)
    assert one.front, "the example task has assemblies that solve it"
    assert {r["id"] for r in one.front} == pareto_front(one.records, one.required_success)
    for r in one.front:
        assert r["solved"] == r["queries"] == len(one.queries)  # required_success 1.0
        assert r["success"] == pytest.approx(r["solved"] / r["queries"])
        assert r["certified"] == r["solved"]
    # Best first: success down, then cost up.
    keys = [(-r["success"], r["cost"]) for r in one.front]
    assert keys == sorted(keys)
    assert [r["id"] for r in one.ranking] == [r["id"] for r in two.ranking]
    assert [r["id"] for r in one.ranking[: len(one.front)]] == [r["id"] for r in one.front]


def test_a_bad_catalogue_is_an_input_error_with_its_place(root, tmp_path):
    text = (root / "examples" / "assembly" / "catalogue.ron").read_text()
    bad = tmp_path / "catalogue.ron"
    bad.write_text(text.replace("min_modules: 4", "min_modules: four"))
    with pytest.raises(hgpp.InputError) as caught:
        hgpp.assemble(root / "examples" / "assembly" / "task.ron", bad)
    e = caught.value
    assert isinstance(e, hgpp.HgppError)
    assert e.file == str(bad)
    offset = bad.read_text().index("four")
    line = bad.read_text().count("\n", 0, offset) + 1
    assert e.line == line and e.column is not None
    assert str(e).startswith(f"{bad}:{line}:")
    with pytest.raises(ValueError):
        hgpp.assemble(root / "examples" / "assembly" / "task.ron", bad, threads=0)
