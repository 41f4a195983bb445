"""The README's examples, run: every code block is tested unless the README marks it skipped.

The README is the expectation; this file holds no expected value. Its conventions (stated for
readers in README.md, "Development: the README is tested"):

* A block is marked by an HTML comment on the line right above its fence:
  ``<!-- readme-test: skip (reason) -->`` (not run; the reason is required),
  ``<!-- readme-test: slow -->`` (run, marked ``slow``: only by its own test, so no later block
  may need what it writes), ``<!-- readme-test: file NAME -->``
  (a YAML/JSON block written to NAME before any block runs), ``<!-- readme-test: script -->``
  (a Python block run as its own script). Options combine with ``;``. A block of any other
  language (``text``, none) must be marked skip.
* Shell blocks (``bash``) run in README order in one work directory that looks like a checkout
  (the repository's top-level entries linked in, and ``benchmarks/`` a folder of links, so that
  what the commands write, ``benchmarks/results/`` too, stays there), with ``splinepath``
  as ``python -m splinepath`` on this checkout's ``src``. A block with ``$ `` lines is a
  transcript: the lines under a ``$ command`` are its output, stdout and stderr as printed;
  ``$ echo $?`` shows an exit code. ``$ cat NAME`` of a file that does not exist yet shows a
  file the example needs: the lines shown are written into it. A block without ``$`` lines is
  a list of commands, each of which must exit 0, or N when its comment says ``(exit N)``.
* Python blocks run in README order in one namespace, in the same work directory. A statement
  ending in ``# -> VALUE`` must be an expression whose ``repr`` is VALUE (an explanation may
  follow after ``  # ``).
* Comparing a shown line with a printed one: runs of spaces are one space; a number is compared
  at the precision shown (2.9552 matches 2.95523, not 2.9554); ``~0.2`` is a number not compared
  (a wall time); ``...`` within a line is any text, and a line ``...`` any lines. The note
  ``splinepath: compiling kernels on first use ...`` depends on numba's cache and is dropped.
"""

from __future__ import annotations

import ast
import io
import json
import os
import re
import shlex
import subprocess
import sys
import tokenize
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
NAME = "README.md"

SHELL = {"bash", "sh", "shell", "console"}
PYTHON = {"python", "py"}
DATA = {"yaml", "yml", "json"}

#: printed lines that depend on the machine's state, not on the example
NOISE = re.compile(r"^splinepath: compiling kernels on first use\b")
TIMEOUT_S = 1200

_MARKER = re.compile(r"^\s*<!--\s*readme-test:\s*(.*?)\s*-->\s*$")
_FENCE = re.compile(r"^(\s*)(`{3,})\s*([\w+-]*)\s*$")
_EXPECT = re.compile(r"^#\s*->\s*(.*?)(?:\s{2,}#\s.*)?$")
_NUM = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
_TOKEN = re.compile(rf"(?P<wild>\.\.\.)|~(?P<approx>{_NUM})|(?<![\w.])(?P<num>{_NUM})")
_RC = re.compile("\x1erc=(\\d+)\x1e\n")


class ReadmeFormatError(ValueError):
    """A README block or marker this test cannot read."""


@dataclass(frozen=True)
class Block:
    """One fenced code block of the README."""

    line: int  #: the opening fence's line (1-based)
    lang: str
    lines: tuple[tuple[int, str], ...]  #: (README line, text without the fence's indent)
    skip: str | None = None
    slow: bool = False
    file: str | None = None
    script: bool = False

    @property
    def kind(self) -> str | None:
        for kind, langs in (("shell", SHELL), ("python", PYTHON), ("data", DATA)):
            if self.lang in langs:
                return kind
        return None

    @property
    def id(self) -> str:
        return f"L{self.line}-{self.lang or 'plain'}"

    @property
    def text(self) -> str:
        return "".join(t + "\n" for _, t in self.lines)


def _options(text: str, line: int) -> dict[str, object]:
    opts: dict[str, object] = {}
    for part in (p.strip() for p in re.split(r";(?![^()]*\))", text)):
        if m := re.fullmatch(r"skip\s*\((.+)\)", part):
            opts["skip"] = m.group(1).strip()
        elif part == "slow":
            opts["slow"] = True
        elif part == "script":
            opts["script"] = True
        elif m := re.fullmatch(r"file\s+(\S+)", part):
            opts["file"] = m.group(1)
        else:
            raise ReadmeFormatError(
                f"{NAME}:{line}: unknown readme-test option {part!r} "
                "(skip (reason), slow, file NAME, script; joined by ';')"
            )
    return opts


def parse_readme(text: str) -> list[Block]:
    """The fenced blocks of a Markdown text, with the readme-test options marked above them."""
    lines = text.splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = m.group(1), m.group(2), m.group(3).lower()
        opts: dict[str, object] = {}
        if i > 0 and (mm := _MARKER.match(lines[i - 1])):
            opts = _options(mm.group(1), i)
        body: list[tuple[int, str]] = []
        j = i + 1
        while j < len(lines) and not re.fullmatch(rf"\s*{fence}\s*", lines[j]):
            raw = lines[j]
            body.append((j + 1, raw[len(indent):] if raw.startswith(indent) else raw.lstrip()))
            j += 1
        if j == len(lines):
            raise ReadmeFormatError(f"{NAME}:{i + 1}: the block is never closed")
        blocks.append(Block(i + 1, lang, tuple(body), **opts))  # type: ignore[arg-type]
        i = j + 1
    return blocks


# -- comparing what is shown with what is printed -------------------------------------------
def _norm(text: str) -> str:
    return " ".join(text.split())


def _parts(shown: str) -> tuple[list[tuple[str, str]], list[str]]:
    """The shown line as regex parts (each with the shown text it stands for), and its numbers."""
    parts: list[tuple[str, str]] = []
    numbers: list[str] = []
    pos = 0
    for m in _TOKEN.finditer(shown):
        parts += [(re.escape(c), c) for c in shown[pos:m.start()]]
        if m.group("wild"):
            parts.append((".*?", m.group()))
        elif m.group("approx"):
            parts.append((f"(?:{_NUM})", m.group()))
        else:
            parts.append((f"({_NUM})", m.group()))
            numbers.append(m.group("num"))
        pos = m.end()
    parts += [(re.escape(c), c) for c in shown[pos:]]
    return parts, numbers


def _where(parts: list[tuple[str, str]], printed: str) -> str:
    """Where the printed text leaves the shown one: the longest shown prefix that matches."""
    k = len(parts)
    while k and not re.match("".join(p for p, _ in parts[:k]), printed, re.DOTALL):
        k -= 1
    m = re.match("".join(p for p, _ in parts[:k]), printed, re.DOTALL)
    at = m.end() if m else 0
    shown_rest = "".join(t for _, t in parts[k:])
    return f"from character {at + 1}: shown {shown_rest[:40]!r}, printed {printed[at:at + 40]!r}"


def _tolerance(shown: str) -> float:
    mantissa, _, exponent = shown.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def line_differences(shown: str, printed: str) -> list[str]:
    """Why a printed line is not the shown one (empty: it is), under the conventions above."""
    shown, printed = _norm(shown), _norm(printed)
    parts, numbers = _parts(shown)
    m = re.fullmatch("".join(p for p, _ in parts), printed, re.DOTALL)
    if m is None:
        return ["the printed text differs " + _where(parts, printed)]
    out = []
    for k, s in enumerate(numbers):
        p = m.group(k + 1)
        if abs(float(p) - float(s)) > _tolerance(s) * (1 + 1e-9):
            where = f"the {len(s.split('.')[1])} decimals shown" if "." in s else "the integer shown"
            out.append(f"{s} shown, {p} printed (not equal at {where})")
    return out


def _pair(line: int, what: str, shown: str, printed: str) -> list[str]:
    diffs = line_differences(shown, printed)
    head = f"{NAME}:{line}{what}: "
    return [head + d + f"\n      shown:   {shown.strip()}\n      printed: {printed.strip()}" for d in diffs]


def output_differences(
    expected: Sequence[tuple[int, str]], printed: Sequence[str], *, line: int, what: str = ""
) -> list[str]:
    """Shown lines (README line, text) against printed lines; a shown line ``...`` is any lines."""
    exp = [(n, t) for n, t in expected if t.strip()]
    got = [t for t in printed if t.strip() and not NOISE.match(t)]
    segments: list[list[tuple[int, str]]] = [[]]
    for n, t in exp:
        if t.strip() == "...":
            segments.append([])
        else:
            segments[-1].append((n, t))
    anchored_start, anchored_end = bool(segments[0]) or len(segments) == 1, len(segments) == 1
    if anchored_end:
        problems: list[str] = []
        for k in range(max(len(exp), len(got))):
            if k >= len(got):
                problems.append(f"{NAME}:{exp[k][0]}{what}: shown, but not printed\n      shown:   {exp[k][1].strip()}")
            elif k >= len(exp):
                problems.append(f"{NAME}:{line}{what}: printed, but not shown\n      printed: {got[k].strip()}")
            else:
                problems += _pair(exp[k][0], what, exp[k][1], got[k])
        return problems
    pos = 0
    for s, seg in enumerate(segments):
        if not seg:
            continue
        starts = [pos] if (s == 0 and anchored_start) else range(pos, len(got) - len(seg) + 1)
        if s == len(segments) - 1 and exp[-1][1].strip() != "...":
            starts = [len(got) - len(seg)] if len(got) - len(seg) >= pos else []
        found = next(
            (k for k in starts if all(not line_differences(t, got[k + i]) for i, (_, t) in enumerate(seg))), None
        )
        if found is None:
            shown = "\n".join(f"      shown:   {t.strip()}" for _, t in seg)
            printed = "\n".join(f"      printed: {t.strip()}" for t in got) or "      printed: (nothing)"
            return [f"{NAME}:{seg[0][0]}{what}: these shown lines are not printed (in this order)\n{shown}\n{printed}"]
        pos = found + len(seg)
    return []


# -- running the blocks ------------------------------------------------------------------------
@dataclass
class Command:
    line: int
    text: str
    output: list[tuple[int, str]] = field(default_factory=list)
    exit_code: int | None = None  #: a command list's expected exit code; None in a transcript


def shell_commands(block: Block) -> tuple[bool, list[Command]]:
    """(is a transcript, its commands) of a shell block."""
    lines = list(block.lines)
    transcript = any(t.startswith("$ ") for _, t in lines)
    cmds: list[Command] = []
    i = 0
    while i < len(lines):
        n, t = lines[i]
        i += 1
        if transcript and not t.startswith("$ "):
            if not cmds:
                if t.strip():
                    raise ReadmeFormatError(f"{NAME}:{n}: output shown before any '$ ' command")
                continue
            cmds[-1].output.append((n, t))
            continue
        if not transcript and (not t.strip() or t.lstrip().startswith("#")):
            continue
        text = t[2:] if transcript else t
        while text.endswith("\\") and i < len(lines):
            text += "\n" + lines[i][1]
            i += 1
        code = None if transcript else int(m.group(1)) if (m := re.search(r"#.*\(exit (\d+)", text)) else 0
        cmds.append(Command(n, text, exit_code=code))
    return transcript, cmds


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src")] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["PYTHONUNBUFFERED"] = "1"  # stdout and stderr in the order printed, as on a terminal
    env["README_TEST_PYTHON"] = sys.executable
    return env


def make_workdir(path: Path) -> Path:
    """A directory that looks like a checkout: the repository's files linked in, its outputs its own."""
    for entry in ROOT.iterdir():
        if entry.name.startswith(".") or entry.name in {"results", "benchmarks"}:
            continue
        (path / entry.name).symlink_to(entry)
    bench = path / "benchmarks"
    bench.mkdir()
    for entry in (ROOT / "benchmarks").iterdir():
        if entry.name not in {"results", "__pycache__"}:
            (bench / entry.name).symlink_to(entry)
    return path


class Runner:
    """Runs the README's blocks in order in one work directory and one Python namespace."""

    def __init__(self, blocks: Sequence[Block], workdir: Path) -> None:
        self.blocks = list(blocks)
        self.workdir = workdir
        self.namespace: dict[str, object] = {"__name__": "readme"}
        self.results: dict[int, list[str]] = {}
        for b in self.blocks:
            if b.file and not b.skip:
                (workdir / b.file).write_text(b.text, encoding="utf-8")

    def run(self, block: Block) -> list[str]:
        """The differences of ``block``, after running the blocks before it (slow ones only by their test)."""
        for b in self.blocks:
            if b.line >= block.line:
                break
            if b.line not in self.results and not b.skip and not b.slow:
                self.results[b.line] = self._run(b)
        if block.line not in self.results:
            self.results[block.line] = self._run(block)
        return self.results[block.line]

    def _run(self, b: Block) -> list[str]:
        if b.kind == "shell":
            return self._shell(b)
        if b.kind == "python":
            return self._script(b) if b.script else self._python(b)
        if b.kind == "data":
            try:
                json.loads(b.text) if b.lang == "json" else yaml.safe_load(b.text)
            except (ValueError, yaml.YAMLError) as e:
                return [f"{NAME}:{b.line}: the {b.lang} does not parse: {e}"]
            return []
        return [f"{NAME}:{b.line}: no language this test runs ({b.lang or 'none'}): "
                "mark it <!-- readme-test: skip (reason) -->"]

    # shell
    def _shell(self, b: Block) -> list[str]:
        transcript, cmds = shell_commands(b)
        script = [
            "exec 2>&1",
            'splinepath() { "$README_TEST_PYTHON" -m splinepath "$@"; }',
            'python() { "$README_TEST_PYTHON" "$@"; }',
            'python3() { "$README_TEST_PYTHON" "$@"; }',
            "__rc=0",
        ]
        for c in cmds:
            words = shlex.split(c.text, comments=True) if transcript else []
            if words[:1] == ["cat"] and len(words) == 2 and not (self.workdir / words[1]).exists():
                (self.workdir / words[1]).write_text("".join(t + "\n" for _, t in c.output), encoding="utf-8")
            script += [f"(exit $__rc); {c.text}", "__rc=$?", "printf '\\036rc=%s\\036\\n' \"$__rc\""]
        try:
            proc = subprocess.run(["bash", "-c", "\n".join(script)], cwd=self.workdir, env=_env(),
                                  stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return [f"{NAME}:{b.line}: the block did not finish in {TIMEOUT_S} s"]
        pieces = _RC.split(proc.stdout)
        outputs = [(pieces[k], int(pieces[k + 1])) for k in range(0, len(pieces) - 1, 2)]
        problems: list[str] = []
        for c, (out, code) in zip(cmds, outputs):
            what = f" `{c.text.splitlines()[0]}`"
            if transcript:
                problems += output_differences(c.output, out.splitlines(), line=c.line, what=what)
            elif code != c.exit_code:
                tail = "\n".join("      | " + t for t in out.splitlines()[-8:])
                problems.append(f"{NAME}:{c.line}{what}: exit {code}, expected {c.exit_code} "
                                f"(a comment '(exit {code})' says it is right)\n{tail}")
        if len(outputs) < len(cmds):
            problems.append(f"{NAME}:{b.line}: the shell stopped after {len(outputs)} of {len(cmds)} commands")
        return problems

    # python
    def _script(self, b: Block) -> list[str]:
        if any(_EXPECT.match(c) for c in _comments(b.text)):
            return [f"{NAME}:{b.line}: '# ->' is not read in a script block"]
        path = self.workdir / f"readme_block_{b.line}.py"
        path.write_text(b.text, encoding="utf-8")
        try:
            proc = subprocess.run([sys.executable, path.name], cwd=self.workdir, env=_env(),
                                  stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return [f"{NAME}:{b.line}: the script did not finish in {TIMEOUT_S} s"]
        err = [t for t in proc.stderr.splitlines() if not NOISE.match(t)]
        if proc.returncode != 0 or err:
            return [f"{NAME}:{b.line}: the script exited {proc.returncode}, stderr:\n"
                    + "\n".join("      | " + t for t in err[-15:])]
        return []

    def _python(self, b: Block) -> list[str]:
        offset = b.lines[0][0] - 1 if b.lines else 0
        expected = {n + offset: e for n, e in _expectations(b.text)}
        try:
            tree = ast.parse(b.text, filename=NAME)
        except SyntaxError as e:
            return [f"{NAME}:{(e.lineno or 0) + offset}: {e.msg}"]
        ast.increment_lineno(tree, offset)
        problems: list[str] = []
        used: set[int] = set()
        cwd = os.getcwd()
        os.chdir(self.workdir)
        try:
            for stmt in tree.body:
                end = stmt.end_lineno or stmt.lineno
                mine = [(n, e) for n, e in expected.items() if stmt.lineno <= n <= end]
                used.update(n for n, _ in mine)
                source = ast.unparse(stmt)
                try:
                    if not mine:
                        exec(compile(ast.Module([stmt], []), NAME, "exec"), self.namespace)
                        continue
                    if not isinstance(stmt, ast.Expr) or len(mine) > 1:
                        problems.append(f"{NAME}:{mine[0][0]}: '# ->' must end one expression statement")
                        continue
                    value = eval(compile(ast.Expression(stmt.value), NAME, "eval"), self.namespace)
                except Exception as e:  # an example that raises is a difference, and ends its block
                    problems.append(f"{NAME}:{stmt.lineno}: `{source.splitlines()[0]}` raised "
                                    f"{type(e).__name__}: {e}")
                    break
                problems += _pair(mine[0][0], f" `{source.strip()}`", mine[0][1], repr(value))
        finally:
            os.chdir(cwd)
        problems += [f"{NAME}:{n}: '# ->' follows no expression" for n in expected if n not in used
                     and not problems]
        return problems


def _comments(text: str) -> list[str]:
    return [c for _, c in _comment_tokens(text)]


def _comment_tokens(text: str) -> list[tuple[int, str]]:
    try:
        return [(t.start[0], t.string) for t in tokenize.generate_tokens(io.StringIO(text).readline)
                if t.type == tokenize.COMMENT]
    except (tokenize.TokenError, SyntaxError):
        return []


def _expectations(text: str) -> list[tuple[int, str]]:
    """(line within the block, VALUE) of each ``# -> VALUE`` comment."""
    return [(n, m.group(1)) for n, c in _comment_tokens(text) if (m := _EXPECT.match(c))]


# -- the tests ---------------------------------------------------------------------------------
BLOCKS = parse_readme(README.read_text(encoding="utf-8"))


def _param(b: Block) -> object:
    marks: list[pytest.MarkDecorator] = []
    if b.skip:
        marks.append(pytest.mark.skip(reason=f"{NAME}:{b.line}: {b.skip}"))
    if b.slow:
        marks.append(pytest.mark.slow)
    return pytest.param(b, id=b.id, marks=marks)


@pytest.fixture(scope="module")
def runner(tmp_path_factory: pytest.TempPathFactory) -> Runner:
    return Runner(BLOCKS, make_workdir(tmp_path_factory.mktemp("readme")))


@pytest.mark.parametrize("block", [_param(b) for b in BLOCKS])
def test_readme_block(block: Block, runner: Runner) -> None:
    problems = runner.run(block)
    if problems:
        head = f"{NAME}, the {block.lang or 'plain'} block at line {block.line}: {len(problems)} difference(s)\n"
        pytest.fail(head + "\n".join(problems), pytrace=False)


def test_the_readme_has_blocks_of_each_kind_tested() -> None:
    tested = {b.kind for b in BLOCKS if not b.skip}
    assert {"shell", "python", "data"} <= tested, tested


# -- the conventions themselves ----------------------------------------------------------------
@pytest.mark.parametrize(
    ("shown", "printed", "same"),
    [
        ("length 2.9552 m", "length 2.955232 m", True),
        ("length 2.9552 m", "length 2.9554 m", False),
        ("(True, 2.9552)", "(True, 2.955232873796985)", True),
        ("(True, 2.9552)", "(False, 2.9552)", False),
        ("167 intervals", "168 intervals", False),
        ("clearance 0.000141 m | ~0.225 s", "clearance 0.000141 m | 50.423 s", True),
        ("scenario-3-serpentine seed 1", "scenario-3-serpentine seed 1", True),
        ("scenario-3-serpentine seed 1", "scenario-4-serpentine seed 1", False),
        ("at (0.7966, -0.0034); ...", "at (0.796637, -0.003363); the dense path ...", True),
        ("1e-9 of the diagonal", "1.0e-09 of the diagonal", True),
        ("1e-9 of the diagonal", "2e-9 of the diagonal", False),
        ("exit  4", "exit 4", True),
        ("obstacles 0, 1 sealed", "obstacles 1, 0 sealed", False),
    ],
)
def test_a_shown_line_is_compared_at_its_precision(shown: str, printed: str, same: bool) -> None:
    assert (not line_differences(shown, printed)) is same


def test_shown_lines_and_wildcard_lines() -> None:
    shown = [(1, "a 1.5"), (2, "..."), (3, "z")]
    assert not output_differences(shown, ["a 1.52", "b", "c", "z"], line=1)
    assert output_differences(shown, ["a 1.52", "b"], line=1)
    assert not output_differences([(1, "x"), (2, "y")], ["x", "splinepath: compiling kernels on first use", "y"], line=1)
    assert output_differences([(1, "x")], ["x", "y"], line=1)
    assert output_differences([(1, "x"), (2, "y")], ["x"], line=1)


def test_a_command_list_and_a_transcript_are_read() -> None:
    blocks = parse_readme(
        "<!-- readme-test: slow -->\n```bash\nsplinepath plan 4   # the paper's (exit 3)\n"
        "splinepath plan 1 \\\n  --seed 1\n```\n\n```bash\n$ cat w.json   # a world\n{}\n"
        "$ splinepath plan w.json\nsplinepath: error: x\n$ echo $?\n1\n```\n"
    )
    assert blocks[0].slow and not blocks[1].slow
    transcript, cmds = shell_commands(blocks[0])
    assert not transcript and [c.exit_code for c in cmds] == [3, 0]
    assert cmds[1].text == "splinepath plan 1 \\\n  --seed 1"
    transcript, cmds = shell_commands(blocks[1])
    assert transcript and [c.text for c in cmds][1:] == ["splinepath plan w.json", "echo $?"]
    assert [t for _, t in cmds[2].output] == ["1"]


def test_a_bad_marker_is_refused() -> None:
    with pytest.raises(ReadmeFormatError, match="unknown readme-test option 'skipp'"):
        parse_readme("<!-- readme-test: skipp -->\n```bash\nls\n```\n")
    with pytest.raises(ReadmeFormatError, match="unknown readme-test option 'skip'"):
        parse_readme("<!-- readme-test: skip -->\n```bash\nls\n```\n")


def test_python_expectations_are_read() -> None:
    text = "x = 2\nx * 1.5  # -> 3.0  # an explanation\ny = x  # not checked\n"
    assert _expectations(text) == [(2, "3.0")]
