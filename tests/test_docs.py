"""The docs cannot rot silently: their command lines parse, their links resolve, the README's policy figures are
the policies' own, and no tracked text tells how the project was made (a comment says why, not who or when)."""

import argparse
import importlib
import re
import shlex
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# how the project was made, not what it is: work periods, tracker numbers, machine paths, abandoned-run labels,
# commits given as instructions
HISTORY = re.compile("|".join([
    r"\bsessions? \d+", r"\bsession[- ]\d+", r"\bsession's\b", r"\b(this|that|the|each|a) session\b",
    r"\bissue[- ]\d+", r"\bissue's\b", r"/" + r"work/", r"\bnot adopted\b",
    r"\bcommits? (?=[a-f]*\d)[0-9a-f]{7,40}\b", r"\bgit (show|checkout) (?=[a-f]*\d)[0-9a-f]{7,40}\b",
    r"\bat (?=[a-f]*\d)[0-9a-f]{7}\b(?=[ ,;)])",
]), re.IGNORECASE)
TEXT_SUFFIXES = {".md", ".py", ".yaml", ".yml", ".csv", ".txt", ".json", ".toml", ".cfg", ".sh", ".xml", ""}
SCRIPT = re.compile(r"(?:^|/)legged_gym/scripts/(\w+)\.py$")
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
FIGURE = re.compile(r"`(\w+=[0-9][0-9.]*(?:\+-[0-9.]+)?)`")


def tracked(*patterns: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files", "-z", *patterns], cwd=ROOT, capture_output=True, check=True).stdout
    return [ROOT / p for p in out.decode().split("\0") if p and (ROOT / p).is_file()]


def markdown_files() -> list[Path]:
    return [p for p in tracked("*.md") if "results" not in p.relative_to(ROOT).parts[:2]]


def guides() -> list[Path]:
    """The README and the guides whose code blocks are instructions (generated reports excluded)."""
    return [ROOT / "README.md", *sorted(p for p in tracked("docs/*.md") if p.parent == ROOT / "docs")]


# --- the history guard -----------------------------------------------------------------------------------------

def history_lines(text: str) -> list[str]:
    return [f"{i}: {line.strip()}" for i, line in enumerate(text.splitlines(), 1) if HISTORY.search(line)]


def test_history_guard_catches_what_it_should_and_passes_the_rest():
    period, tracker = "sess" + "ion", "iss" + "ue"  # spelled in parts, so that this file tells no history itself
    for bad in (f"measured in {period} 23", f"as {tracker} 37 asks", f"the {period}'s end", "see /" + "work/probe.py",
                "### The joint history (not " + "adopted)", "the export at commit 000fe97", "git checkout 3c36735 first"):
        assert history_lines(bad), bad
    for fine in ('@pytest.fixture(scope="session")', "session = ReferenceEvaluator(model)", "an issue with the CRC",
                 "a commit message", "the policy's 1,400 iterations"):
        assert not history_lines(fine), fine


def test_no_tracked_text_tells_how_the_project_was_made():
    found = []
    for path in tracked():
        if path.suffix not in TEXT_SUFFIXES or path == Path(__file__).resolve():
            continue
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue  # binary
        found += [f"{path.relative_to(ROOT)}:{line}" for line in history_lines(text)]
    assert not found, "history in tracked text (say why, not who or when):\n" + "\n".join(found)


# --- command lines ---------------------------------------------------------------------------------------------

def code_blocks(text: str) -> list[str]:
    return re.findall(r"^```(?:bash|sh|shell)?\n(.*?)^```", text, re.MULTILINE | re.DOTALL)


def script_commands(block: str) -> list[tuple[str, list[str]]]:
    """(script name, its arguments) of every `legged_gym/scripts/<name>.py` call in a shell block."""
    calls = []
    for line in block.replace("\\\n", " ").splitlines():
        lexer = shlex.shlex(line, posix=True, punctuation_chars=";&|")
        lexer.whitespace_split, lexer.commenters = True, "#"
        segment: list[str] = []
        for token in [*lexer, ";"]:
            if token and set(token) <= set(";&|"):
                for i, word in enumerate(segment):
                    match = SCRIPT.search(word)
                    if match:
                        calls.append((match.group(1), segment[i + 1:]))
                        break
                segment = []
            else:
                segment.append(token)
    return calls


class Parsed(Exception):
    pass


def parse_only(script: str, argv: list[str], monkeypatch) -> str:
    """'' when the script's own argument parser accepts argv (nothing runs), else its complaint."""
    try:
        module = importlib.import_module(f"legged_gym.scripts.{script}")
    except ModuleNotFoundError as err:
        if err.name and err.name.startswith(f"legged_gym.scripts.{script}"):
            return f"no script legged_gym/scripts/{script}.py"
        pytest.skip(f"{script} needs {err.name}")
    real = argparse.ArgumentParser.parse_args

    def parse_and_stop(self, args=None, namespace=None):
        raise Parsed(real(self, args, namespace))
    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", parse_and_stop)
    try:
        module.main(argv)
    except Parsed:
        return ""
    except SystemExit as err:
        return f"{script}.py {' '.join(argv)}: argument parser exited with {err.code}"
    finally:
        monkeypatch.setattr(argparse.ArgumentParser, "parse_args", real)
    return f"{script}.py {' '.join(argv)}: main returned before parsing its arguments"


def documented_commands() -> list[tuple[str, str, list[str]]]:
    return [(f"{path.relative_to(ROOT)}", script, argv) for path in guides()
            for block in code_blocks(path.read_text()) for script, argv in script_commands(block)]


def test_the_docs_have_commands_to_check():
    scripts = {script for _, script, _ in documented_commands()}
    assert {"play", "evaluate", "train", "deploy_mujoco", "deploy_go2", "go2_dds_sim", "robustness"} <= scripts


@pytest.mark.parametrize("where,script,argv", documented_commands(), ids=lambda v: v if isinstance(v, str) else None)
def test_every_documented_command_line_parses(where, script, argv, monkeypatch, capsys):
    problem = parse_only(script, argv, monkeypatch)
    assert not problem, f"{where}: {problem}\n{capsys.readouterr().err}"


def test_the_command_check_fails_on_a_wrong_flag_or_script(monkeypatch):
    (call,) = script_commands("python legged_gym/scripts/play.py --pretrained --no_such_flag 1  # a comment")
    assert call == ("play", ["--pretrained", "--no_such_flag", "1"])
    assert parse_only(*call, monkeypatch)
    assert parse_only("no_such_script", [], monkeypatch)
    assert not parse_only("play", ["--pretrained", "--command", "1.0,0,0"], monkeypatch)
    block = "python legged_gym/scripts/go2_dds_sim.py --pretrained --keyboard &\ntaskset -c 0 python \\\n" \
            "    legged_gym/scripts/deploy_go2.py --net lo && python legged_gym/scripts/plot_run.py a.mcap"
    assert [s for s, _ in script_commands(block)] == ["go2_dds_sim", "deploy_go2", "plot_run"]


# --- links and anchors -----------------------------------------------------------------------------------------

def slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def prose(text: str) -> str:
    return re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)


def anchors(path: Path) -> set[str]:
    return {slug(m) for m in re.findall(r"^#{1,6} (.+)$", prose(path.read_text()), re.MULTILINE)}


def dead_links(path: Path) -> list[str]:
    dead = []
    for groups in LINK.findall(prose(path.read_text())):
        target = groups[0] or groups[1]
        if re.match(r"^[a-z]+:", target):
            continue  # https:, mailto:
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        if not dest.exists():
            dead.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            dead.append(f"{target}: no such heading in {dest.name}")
    return dead


def test_every_relative_link_and_anchor_resolves():
    dead = [f"{path.relative_to(ROOT)}: {d}" for path in markdown_files() for d in dead_links(path)]
    assert not dead, "dead links:\n" + "\n".join(dead)


def test_the_link_check_fails_on_a_dead_link_or_anchor(tmp_path):
    (tmp_path / "b.md").write_text("# Title\n\n## The go2_sata_robot recipe: stages\n")
    (tmp_path / "a.md").write_text("[ok](b.md#the-go2_sata_robot-recipe-stages) [self](#top)\n\n# Top\n\n"
                                   "[gone](c.md) [bad](b.md#nope)\n```\n[in code](nowhere.md)\n```\n")
    assert [d.split(":")[0] for d in dead_links(tmp_path / "a.md")] == ["c.md", "b.md#nope"]


# --- the README's figures --------------------------------------------------------------------------------------

def figure_mismatches(readme: str, base: Path) -> list[str]:
    """Each `name=value` figure in a table row that links a policy's README, where that README lacks it."""
    bad = []
    for row in readme.splitlines():
        if not row.startswith("|"):
            continue
        for target in re.findall(r"\]\(((?:\.\./)*resources/policies/[\w.]+/README\.md)\)", row):
            own = (base / target).read_text() if (base / target).is_file() else ""
            bad += [f"{target}: {fig}" for fig in FIGURE.findall(row)
                    if not re.search(rf"(?<![\w.]){re.escape(fig)}(?![\d])", own)]
    return bad


def test_the_readme_quotes_figures_for_its_policies():
    rows = [r for r in (ROOT / "README.md").read_text().splitlines() if "resources/policies/" in r and r.startswith("|")]
    assert rows and all(FIGURE.search(r) for r in rows), rows


def test_every_figure_the_readme_quotes_is_its_policys_own():
    bad = figure_mismatches((ROOT / "README.md").read_text(), ROOT)
    assert not bad, "README figures not in the policy's README:\n" + "\n".join(bad)


def test_the_figure_check_fails_on_a_figure_that_differs(tmp_path):
    (tmp_path / "resources/policies/p").mkdir(parents=True)
    (tmp_path / "resources/policies/p/README.md").write_text("eval: flat_vx_err=0.075 rough_vx_err=0.107+-0.006\n")
    row = "| [p](resources/policies/p/README.md) | x | `rough_vx_err={}` |"
    assert not figure_mismatches(row.format("0.107+-0.006"), tmp_path)
    assert figure_mismatches(row.format("0.105"), tmp_path)
    assert figure_mismatches(row.format("0.10"), tmp_path)


# --- generated reports -----------------------------------------------------------------------------------------

def test_generated_reports_go_to_logs_unless_out_names_a_file():
    from legged_gym.scripts import ablation, robustness
    from legged_gym.utils.runs import LOG_ROOT
    for script in (robustness, ablation):
        out = Path(script.parse_args([]).out)
        assert LOG_ROOT in out.parents, out
        assert Path(script.parse_args(["--out", "r.md"]).out) == Path("r.md")
