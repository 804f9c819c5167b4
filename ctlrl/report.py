"""``ctlrl report``: the stored results as Markdown pages, an index and one page per chapter.

The index has one row per chapter (figures drawn, claims by status, the profile's steps and seeds);
a chapter page has, per figure, the image, the dissertation's caption (``data/captions.yaml``) and
the claims it supports with their verdicts and measured values, then the chapter's reading, prose
kept in ``docs/readings/chapterN.md`` and included with its value blocks filled from the same verdicts
(``readme.fill_values``, written back to the reading). Every number in the generated part comes from the
results; the images are drawn from them (``figures.render``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import yaml

from . import claims as cl
from . import plan as pl
from .claims.rule import MAX_SEEDS
from .figures import FIGURES, FigureDef, MissingRuns, drawn, file_stem, render
from .figures.chapter6 import pretrain_end
from .readme import fill_values
from .results import Results

WEB_DPI = 60  # the report's images: a page of 10 figures loads in well under a second
READINGS = Path("docs") / "readings"
BANDS = (
    "*Curves:* the mean over seeds; the shaded band its 95% Student-t interval, the interval the verdicts "
    "read (clipped to [0, 1] for rates); a curve of one seed has no band. The legend gives the seeds."
)


def captions() -> dict[str, str]:
    """The dissertation's figure captions by figure number (its 'Fig. N.M: ...' lines, first sentence)."""
    return yaml.safe_load(resources.files("ctlrl").joinpath("data/captions.yaml").read_text())


COLOURS = re.compile(r"\b(red|blue|green|purple)\b")


def figure_notes(number: str, caption: str | None, results: Results, profile: str) -> list[str]:
    """What the dissertation's caption says that this figure does not: its colours (here the legend's), and
    K_pre, the end of pre-training, at this profile (Chapter 6: pre-training updates plus the steps before
    updates begin, in environment steps, as the figure's dotted line; figures/chapter6.pretrain_end)."""
    notes = []
    if caption and COLOURS.search(caption):
        notes.append("the colours are the legend's, not the dissertation's")
    if caption and "K_{pre}" in caption:
        ends = {
            end
            for exp in results.catalog.feeding(number)
            for v in exp.feeds(number)
            if (end := pretrain_end(exp, v, profile))
        }
        if ends:
            notes.append(f"K_pre at `{profile}` is {' and '.join(f'{e:,}' for e in sorted(ends))} steps (dotted line)")
    return notes


def chapter_of(fdef: FigureDef, results: Results) -> int:
    """A figure's chapter: its number's, else that of the experiments that feed it ('lqr' -> 3)."""
    m = re.match(r"(\d+)\.", fdef.number)
    if m:
        return int(m.group(1))
    names = [exp.name for exp in results.catalog.feeding(fdef.number)]
    found = {int(n[len("chapter")]) for n in names if re.match(r"chapter\d", n)}
    return min(found) if found else 0


@dataclass
class FigureEntry:
    fdef: FigureDef
    has_data: bool
    verdicts: list[cl.Verdict]
    notes: list[str]  # where the dissertation's caption does not describe this figure (figure_notes)


def _has_data(fdef: FigureDef, results: Results, profile: str) -> bool:
    try:
        drawn(results, fdef.number, profile)
    except MissingRuns:
        return False
    return True


def chapters(results: Results, profile: str) -> dict[int, list[FigureEntry]]:
    """Each chapter's figures (registry order) with whether their runs exist and the verdicts of their claims."""
    verdicts = cl.evaluate(results, profile, list(cl.CLAIMS.values()))
    out: dict[int, list[FigureEntry]] = {}
    caps = captions()
    for fdef in FIGURES.values():
        mine = [v for v in verdicts if v.claim.figure == fdef.number]
        notes = figure_notes(fdef.number, caps.get(fdef.number), results, profile)
        entry = FigureEntry(fdef, _has_data(fdef, results, profile), mine, notes)
        out.setdefault(chapter_of(fdef, results), []).append(entry)
    return dict(sorted(out.items()))


def _settings(results: Results, profile: str, chapter: int) -> str:
    """'steps 3e5, seeds 3' style: the distinct (steps, seeds) of the chapter's experiments at ``profile``."""
    seen = []
    for exp in results.catalog:
        if not exp.name.startswith(f"chapter{chapter}-"):
            continue
        cfg = exp.resolve(exp.variant_names[0], profile)
        steps, seeds = cfg["protocol"].get("steps"), len(cfg["seeds"])
        if not isinstance(steps, int):  # an evaluation of stored networks: no training steps
            continue
        item = f"{steps:.0e}".replace("e+0", "e") if steps >= 10000 else str(steps)
        pair = f"{item} steps x {seeds} seed{'s' if seeds > 1 else ''}"
        if pair not in seen:
            seen.append(pair)
    return "; ".join(seen)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def index(
    results: Results, profile: str, source: str, pages: dict[int, list[FigureEntry]], need: dict[str, float]
) -> str:
    verdicts = [v for entries in pages.values() for e in entries for v in e.verdicts]
    present = [s for s in cl.STATUSES if any(v.status == s for v in verdicts)]
    runs_from = getattr(results, "machine_names", lambda: "")()
    lines = [
        f"# Report: the `{profile}` results",
        "",
        f"Generated by `ctlrl report` from `{source}`" + (f" (runs from: {runs_from})" if runs_from else "") + ". "
        "Each chapter page shows every figure the project draws with the dissertation's caption and the "
        "verdicts of its claims, then the chapter's reading.",
        "",
        "| chapter | figures drawn | " + " | ".join(present) + " | settings |",
        "|---|---|" + "---|" * len(present) + "---|",
    ]
    for chapter, entries in pages.items():
        mine = [v for e in entries for v in e.verdicts]
        counts = " | ".join(str(sum(v.status == s for v in mine)) for s in present)
        title = cl.CHAPTER_TITLES.get(chapter, "")
        lines.append(
            f"| [{chapter}: {title}](chapter{chapter}.md) | {sum(e.has_data for e in entries)} of {len(entries)} | "
            f"{counts} | {_settings(results, profile, chapter)} |"
        )
    lines += ["", f"Claims over all chapters: {cl.Summary.of(verdicts).line()}. {cl.family_line(verdicts)}", ""]
    lines += decide_section(need, profile, verdicts)
    return "\n".join(lines)


def open_budgets(results: Results, profile: str) -> dict[str, float]:
    """{claim id: core-hours of the runs its registered seeds still need} (``ctlrl plan``'s estimate)."""
    return pl.budgets(pl.plan(results.catalog, results, profile))


def decide_section(
    need: dict[str, float], profile: str, verdicts: list[cl.Verdict], chapter: int | None = None
) -> list[str]:
    """What would decide each open claim (of ``chapter``, else of all): its registered seeds
    (claims/registered.yaml), the way it leans, the core-hours of the runs its registered seeds still need
    (``need``), and the seeds per side that would decide it at its measured mean and spread (rule.POWER).
    A claim whose registered seeds are all stored and still undecided stays undecided at this profile (the
    registered n is the n): its row says so, with the seeds that would decide."""
    open_ = [v for v in verdicts if v.status in (cl.UNDECIDED, cl.PARTIAL, cl.NO_DATA)]
    registered = cl.registry.load().get(profile, {})
    if not open_:
        return []
    lines = [
        "## What would decide the open claims" + (f" of Chapter {chapter}" if chapter else ""),
        "",
        f"Each open claim (undecided, partial or without data) with the seeds registered for it, the way its "
        f"tests lean, the estimated core-hours of the runs its registered seeds still need (`ctlrl plan "
        f"--profile {profile}` schedules them), and the seeds per side that would decide it with an 80% chance "
        f"at its measured mean and spread. Where no run of the experiment is in the database the estimate is "
        f"the agents bench's update loop on the bench's machine; whole runs have measured 0.4 to 3 times it "
        f"(the calibration in docs/experiments.md), so read it as an order of magnitude. 'all stored': the "
        f"registered seeds are in and the claim stays undecided at `{profile}` (a registered n is not raised "
        f"after its runs); '?': no rate known, or the registered units are not run seeds (runs that learned); "
        f"'-' in the last column: its registered seeds come first.",
        "",
        "| claim | status | registered seeds | leans | core-hours | would decide at |",
        "|---|---|---|---|---|---|",
    ]
    order = lambda v: (v.claim.id not in need, need.get(v.claim.id, 0.0))  # noqa: E731
    for v in sorted(open_, key=order):
        entries = v.registered or registered.get(v.claim.id, {})  # a claim without data: the registry's own entry
        n = _registered_cell(entries.values())
        tests = v.measurement.tests if v.measurement else ()
        undecided = [t for t in tests if t.status == cl.UNDECIDED and not t.too_few]
        leans = sorted({t.leaning for t in undecided})
        lines.append(
            f"| {v.claim.id} | {v.status} | {n} | {', '.join(leans) or '-'} | "
            f"{_hours_cell(v, need)} | {_decide_cell(v, undecided)} |"
        )
    return lines + [""]


def _registered_cell(entries) -> str:
    """The seeds per side registered for a claim's tests (the most of its tests), with the seeds a
    confirmation reads when it starts after its pilot (``first_seed``)."""
    entries = list(entries)
    if not entries:
        return "-"
    e = max(entries, key=lambda e: e["n"])
    first = e.get("first_seed", 0)
    return f"{e['n']} (seeds {first}-{first + e['n'] - 1})" if first else str(e["n"])


def _hours_cell(v: cl.Verdict, need: dict[str, float]) -> str:
    """The core-hours of the runs ``v``'s registered seeds still need; 'all stored' when none is left."""
    hours = need.get(v.claim.id)
    if hours is not None:
        return "?" if hours == float("inf") else f"{hours:.1f}"
    tests = v.measurement.tests if v.measurement else ()
    short = any("registered seeds stored" in t.undecidable for t in tests)  # units the plan cannot count
    short = short or v.status == cl.PARTIAL or v.measurement is None
    return "?" if short else "all stored"


def _decide_cell(v: cl.Verdict, undecided: list) -> str:
    """The most seeds per side any of ``v``'s undecided tests needs to decide; its control where its own
    tests are decided and it waits on that; '-' where its registered seeds are not all in yet."""
    counts = [t.seeds_to_decide for t in undecided if not t.undecidable]
    if not counts:
        tests = v.measurement.tests if v.measurement else ()
        waits = v.claim.control and tests and all(t.status != cl.UNDECIDED for t in tests)
        return f"its control {v.claim.control}" if waits else "-"
    if any(c is None for c in counts):
        return f"> {MAX_SEEDS} seeds"
    return f"{max(counts)} seeds"


def chapter_page(
    chapter: int, entries: list[FigureEntry], profile: str, reading: str | None, need: dict[str, float]
) -> str:
    caps = captions()
    lines = [f"# Chapter {chapter}: {cl.CHAPTER_TITLES.get(chapter, '')}", "", "[Back to the index](index.md)", ""]
    for e in entries:
        number = e.fdef.number
        lines.append(f"## Fig. {number}")
        lines.append("")
        caption = caps.get(number)
        lines.append(f"*Dissertation:* {caption}" if caption else f"*Beyond the dissertation:* {e.fdef.title}.")
        if e.notes:
            lines += ["", f"*Here:* {'; '.join(e.notes)}."]
        lines.append("")
        if e.has_data:
            alt = e.fdef.title.replace("[", "(").replace("]", ")")  # brackets would end Markdown's alt text
            image = f"figures/{file_stem(number, profile)}.png"
            lines.append(f"[![Fig. {number}: {alt}]({image})]({image})")  # a click opens it full size
            if chapter >= 4:
                lines += ["", BANDS]
        else:
            lines.append(f"Not drawn: no runs at `{profile}` (`ctlrl plot --fig {number}` names the command).")
        lines.append("")
        if e.verdicts:
            lines += ["| claim | measured | verdict |", "|---|---|---|"]
            for v in e.verdicts:
                lines.append(
                    f"| **{v.claim.id}**: {_cell(v.claim.text)} ({_cell(v.claim.source)}) | {_cell(v.measured)} | "
                    f"{verdict_badge(v.status)} |"
                )
            lines.append("")
    lines += decide_section(need, profile, [v for e in entries for v in e.verdicts], chapter)
    lines += ["## Reading", ""]
    lines.append(reading.strip() + "\n" if reading else f"(no reading yet: write {READINGS}/chapter{chapter}.md)\n")
    return "\n".join(lines)


def verdict_badge(status: str) -> str:
    """A verdict as a coloured label on the site (docs/css/verdicts.css), plain text where CSS is not read."""
    return f'<span class="verdict {status.replace(" ", "-")}">{status}</span>'


def write(
    results: Results,
    profile: str,
    source: str,
    out_dir: Path,
    readings: Path = READINGS,
    images: bool = True,
    update_readings: bool = False,
) -> list[Path]:
    """Write index.md, chapterN.md and (``images``) figures/*.png under ``out_dir``; ``update_readings``: also
    write the readings' filled value blocks back to them. Returns the files written."""
    pages = chapters(results, profile)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [out_dir / "index.md"]
    need = open_budgets(results, profile)
    written[0].write_text(index(results, profile, source, pages, need))
    verdicts = {v.claim.id: v for entries in pages.values() for e in entries for v in e.verdicts}
    for chapter, entries in pages.items():
        reading_file = readings / f"chapter{chapter}.md"
        reading = None
        if reading_file.is_file():  # its value blocks hold the stored runs' numbers (readme.fill_values)
            text = reading_file.read_text()
            reading = fill_values(text, verdicts, str(reading_file))
            if update_readings and reading != text:
                reading_file.write_text(reading)
                written.append(reading_file)
        page = out_dir / f"chapter{chapter}.md"
        page.write_text(chapter_page(chapter, entries, profile, reading, need))
        written.append(page)
        if images:
            for e in entries:
                if e.has_data:
                    for path in render(e.fdef, results, profile, out_dir / "figures", formats=("png",), dpi=WEB_DPI):
                        if path.suffix == ".png":
                            _for_the_web(path)
    return written


def _for_the_web(path: Path) -> None:
    """A figure as a 128-colour palette PNG: a third of the bytes of the RGBA one, the same picture to the eye
    (plots of a few flat colours and lines)."""
    from PIL import Image

    with Image.open(path) as im:
        small = im.convert("RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT)
    small.save(path, optimize=True)
