"""The one progress bar: drawn when asked, silent (and harmless to update) when not."""

from crawlerlib.progress import progress_bar


def test_a_bar_not_asked_for_draws_nothing_and_ignores_updates(capsys):
    bar = progress_bar(False, 10, "runs", "run")
    bar.update(3)
    bar.close()
    assert bar.disable and capsys.readouterr().err == ""


def test_a_bar_asked_for_counts_and_takes_a_label(capsys):
    bar = progress_bar("sweep of α", 4, "runs", "run")
    bar.update(2)
    assert not bar.disable and bar.n == 2 and bar.desc == "sweep of α"
    bar.close()
    assert "sweep of α" in capsys.readouterr().err
