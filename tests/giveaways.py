"""Finding an exercise's answer on a student's page: what the giveaway test looks for and where.

What gives an exercise away (from its solution and its declaration):

* a line of the solution's code (whitespace and comments ignored, at least ``MIN_LINE`` characters);
* a formula of the solution: any expression of it with at least ``MIN_SIZE`` operations, compared by
  its shape, with every variable a placeholder (``r + gamma * Q[s2].max()`` is
  ``_ + _ * max(_)``, whatever the names), or with at least ``MIN_LITERAL`` operations and the
  same names (``i * n_hand + j``);
* the library function that computes the answer (the exercise's ``answer_in``).

Where (the student edition of the exercise's own notebook):

* every code cell: its expressions by shape, its strings (figure titles, docstrings) and comments as text;
* the code shown in markdown (inline code and code blocks); markdown prose states what to compute,
  so its formulas in mathematical notation are the task, not a giveaway, but a library name in it is;
* the exercise's hint;
* the docstring of every library function the page names before the exercise's check.

A library function that computes the answer may be named on the page only after the exercise's
check (where the page compares the student's function with it); the checker refuses an answer that
calls it.
"""

from __future__ import annotations

import ast
import copy
import inspect
import io
import re
import textwrap
import tokenize
from dataclasses import dataclass

MIN_LINE = 14      # characters of a solution line without whitespace: `return Q` is no giveaway
MIN_SIZE = 3       # operations of a formula compared by shape
MIN_LITERAL = 2    # operations of a formula compared with its names

#: numbers that belong to a formula's shape (1 − γ, x/2); any other number is a placeholder in it
STRUCTURAL = {0.0, 1.0, 2.0}
#: shapes too common to be anyone's answer: the largest difference, how every comparison is written
GENERIC = {("max", "(", "abs", "(", "_", "-", "_", ")", ")")}
#: calls that only convert a value, ignored in a formula's shape
TRANSPARENT = {"float", "int", "asarray", "array", "list", "tuple", "tolist", "item", "bool"}
#: names that are modules, not values: np.sqrt(x) is sqrt(x), x.max() is max(x)
MODULES = {"np", "numpy", "math", "scipy", "special", "stats", "norm"}
#: how the course writes names in mathematical text
GREEK = {"α": "alpha", "γ": "gamma", "ε": "epsilon", "β": "beta", "σ": "sigma", "μ": "mu", "θ": "theta",
         "φ": "phi", "τ": "tau", "δ": "delta", "λ": "lam", "π": "pi", "κ": "kappa"}
MATH = {"·": "*", "×": "*", "−": "-", "–": "-", "÷": "/", "√": "sqrt", "²": "**2", "≥": ">=", "≤": "<=",
        "∞": "_inf", "′": "_next", "ˆ": ""}


@dataclass(frozen=True)
class Formula:
    shape: tuple      # tokens with every name a placeholder
    literal: tuple    # tokens with the names kept
    size: int         # operations
    source: str


# ---------------------------------------------------------------- formulas of code, by their AST

def _call_name(func):
    if isinstance(func, ast.Name):
        return func.id, None
    if isinstance(func, ast.Attribute):
        receiver = None if isinstance(func.value, ast.Name) and func.value.id in MODULES else func.value
        return func.attr, receiver
    return None, None


class _Abstract(ast.NodeTransformer):
    """A formula's shape (names → ``_``) or its literal form (names kept, ``mdp.n_hand`` → ``n_hand``)."""

    def __init__(self, keep_names: bool):
        self.keep_names = keep_names

    def hole(self, node):
        if self.keep_names and isinstance(node, ast.Name):
            return ast.Name(id=node.id.lower(), ctx=ast.Load())
        if self.keep_names and isinstance(node, ast.Attribute):
            return ast.Name(id=node.attr.lower(), ctx=ast.Load())
        return ast.Name(id="_", ctx=ast.Load())

    def visit_Name(self, node):
        return self.hole(node)

    def visit_Attribute(self, node):
        return self.hole(node)

    def visit_Subscript(self, node):
        index = self.visit(node.slice)
        if _size(index) == 0:   # Q[s, a], V[T]: a value
            return self.hole(node.value if self.keep_names else node)
        return ast.Subscript(value=self.hole(node.value), slice=index, ctx=ast.Load())

    def visit_Starred(self, node):
        return self.hole(node)

    def visit_Constant(self, node):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            return ast.Constant(value=node.value if isinstance(node.value, bool) or node.value is None else "S")
        if not self.keep_names and float(node.value) not in STRUCTURAL:
            return ast.Name(id="_", ctx=ast.Load())   # 0.99 or 1000: a parameter of the formula, not its shape
        return ast.Constant(value=float(node.value))

    def visit_Call(self, node):
        name, receiver = _call_name(node.func)
        args = [self.visit(a) for a in node.args]
        keywords = sorted((ast.keyword(arg=k.arg, value=self.visit(k.value)) for k in node.keywords),
                          key=lambda k: k.arg or "")
        if name in TRANSPARENT and len(args) == 1 and receiver is None and not keywords:
            return args[0]
        if name in TRANSPARENT and receiver is not None and not args:
            return self.visit(receiver)
        if receiver is not None:
            args = [self.visit(receiver)] + args
        return ast.Call(func=ast.Name(id=name or "f", ctx=ast.Load()), args=args, keywords=keywords)

    def visit_BinOp(self, node):
        left, right = self.visit(node.left), self.visit(node.right)
        if isinstance(node.op, (ast.Add, ast.Mult)) and ast.dump(right) < ast.dump(left):
            left, right = right, left   # a + b and b + a are one formula
        return ast.BinOp(left=left, op=node.op, right=right)


def _size(node) -> int:
    """Operations: arithmetic, calls, comparisons, and indexing by a computed index."""
    counted = (ast.BinOp, ast.Call, ast.Compare, ast.BoolOp, ast.IfExp)
    return sum(isinstance(n, counted) or (isinstance(n, ast.UnaryOp) and not isinstance(n.operand, ast.Constant))
               or (isinstance(n, ast.Subscript) and any(isinstance(m, counted) for m in ast.walk(n.slice)))
               for n in ast.walk(node))


def _tokens(text: str) -> tuple:
    out = []
    try:
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type in (tokenize.NAME, tokenize.OP, tokenize.NUMBER, tokenize.STRING):
                out.append(tok.string)
    except (tokenize.TokenError, IndentationError, SyntaxError):
        pass
    return tuple(out)


def _forms(node) -> tuple:
    """(shape tokens, literal tokens, size of the shape)."""
    shape = ast.fix_missing_locations(_Abstract(False).visit(_copy(node)))
    literal = ast.fix_missing_locations(_Abstract(True).visit(_copy(node)))
    return _tokens(ast.unparse(shape)), _tokens(ast.unparse(literal)), _size(shape)


def _copy(node):
    return copy.deepcopy(node)


def _parse(code: str):
    code = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in code.splitlines())
    try:
        return ast.parse(code)
    except SyntaxError:
        return None


def formulas(code: str, min_size: int = MIN_LITERAL) -> list[Formula]:
    """Every expression of ``code`` with at least ``min_size`` operations, with its shape and literal form."""
    tree = _parse(code)
    if tree is None:
        return []
    found = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.expr) and not isinstance(node, (ast.JoinedStr, ast.Constant, ast.Lambda)):
            if _size(node) >= min_size:
                shape, literal, size = _forms(node)
                if size >= min_size and shape not in GENERIC:
                    found.setdefault((shape, literal), Formula(shape, literal, size, ast.unparse(node)))
    return list(found.values())


def answer_calls(code: str) -> list[Formula]:
    """The calls a solution returns directly (``return np.clip(delta, -1.0, 1.0)``): one library call is the
    whole answer, so it gives the answer away by its name and arguments alone."""
    tree = _parse(code)
    calls = []
    for node in ast.walk(tree) if tree is not None else ():
        if isinstance(node, ast.Return) and node.value is not None:
            value = _Abstract(True).visit(_copy(node.value))
            if isinstance(value, ast.Call) and value.func.id not in TRANSPARENT:
                shape, literal, _ = _forms(node.value)
                calls.append(Formula(shape, literal, 1, ast.unparse(node.value)))
    return calls


def text_names_call(text: str, call: Formula) -> bool:
    """Whether ``text`` names a returned call with all its keyword arguments and numbers (a hint that says
    ``sorted() with key=percents.get and reverse=True``)."""
    tokens, literal = text_tokens(text), text_tokens(" ".join(call.literal))
    if not literal or literal[0] not in tokens:
        return False
    keywords = [literal[k - 1:k + 2] for k in range(1, len(literal) - 1) if literal[k] == "="]
    numbers = [t for t in literal if re.fullmatch(r"\d+\.\d*", t)]
    return bool(keywords or numbers) and all(_contains(tokens, kw) for kw in keywords) and all(n in tokens for n in numbers)


def code_lines(code: str) -> set[str]:
    """The distinctive lines of ``code``, whitespace and comments removed."""
    lines = set()
    for line in code.splitlines():
        line = re.sub(r"\s+", "", line.split("#")[0])
        if len(line) >= MIN_LINE:
            lines.add(line)
    return lines


# ---------------------------------------------------------------- formulas in text

def text_tokens(text: str) -> tuple:
    """``text`` as formula tokens: mathematical notation spelled as code, names lowercase."""
    for symbol, word in GREEK.items():
        text = text.replace(symbol, f" {word} ")
    for symbol, code in MATH.items():
        text = text.replace(symbol, code)
    text = re.sub(r"\\cdot|\\times", "*", text)
    text = re.sub(r"\bln\s*\(", "log(", text)
    text = re.sub(r"\bln\s+(\w+)", r"log(\1)", text)
    text = re.sub(r"sqrt\s*(\w+)", r"sqrt(\1)", text)
    text = re.sub(r"[{}`$\\]", " ", text)
    text = re.sub(r"\b(\w+)\.(?=[A-Za-z_])", "", text)      # mdp.n_hand → n_hand, np.sqrt → sqrt
    out = []
    for token in re.findall(r"\d+\.?\d*(?:e-?\d+)?|\w+|\*\*|[<>=!]=|[-+*/()\[\],<>=%]", text):
        out.append(str(float(token)) if re.fullmatch(r"\d+\.?\d*(?:e-?\d+)?", token) else token.lower())
    return tuple(out)


def _abstract_text(tokens: tuple) -> tuple:
    """Names become ``_`` unless they are called."""
    out = []
    for k, tok in enumerate(tokens):
        called = k + 1 < len(tokens) and tokens[k + 1] == "("
        out.append("_" if re.fullmatch(r"[^\W\d]\w*", tok) and not called and tok not in ("True", "False") else tok)
    return tuple(out)


def _contains(haystack: tuple, needle: tuple) -> bool:
    n = len(needle)
    return n > 0 and any(haystack[k:k + n] == needle for k in range(len(haystack) - n + 1))


def text_has(text: str, formula: Formula) -> bool:
    tokens = text_tokens(text)
    if formula.size >= MIN_SIZE and _contains(_abstract_text(tokens), _abstract_text(formula.shape)):
        return True
    return formula.size >= MIN_LITERAL and _contains(tokens, text_tokens(" ".join(formula.literal)))


# ---------------------------------------------------------------- the page

def markdown_code(text: str) -> str:
    """The code shown in a markdown cell: its code blocks and inline code."""
    blocks = re.findall(r"```.*?\n(.*?)```", text, re.S)
    inline = re.findall(r"`([^`\n]+)`", re.sub(r"```.*?```", "", text, flags=re.S))
    return "\n".join(blocks + inline)


#: calls whose string arguments are prose shown on the page, read like a markdown cell (only their code):
#: displayed markdown, the claim table's rows, the recap
PROSE_CALLS = {"Markdown", "add", "recap"}


def code_texts(code: str) -> list[str]:
    """The strings (titles, docstrings, messages) and comments of a code cell; of the prose it displays
    (:data:`PROSE_CALLS`), only the code it shows."""
    tree = _parse(code)
    texts = [m.group(1) for m in re.finditer(r"#(.*)$", code, re.M)]
    if tree is None:
        return texts
    prose = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _call_name(node.func)[0] in PROSE_CALLS:
            for arg in [*node.args, *(k.value for k in node.keywords)]:
                prose.update(id(n) for n in ast.walk(arg))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            texts.append(markdown_code(node.value) if id(node) in prose else node.value)
        elif isinstance(node, ast.JoinedStr):
            text = ast.get_source_segment(code, node) or ""
            texts.append(markdown_code(text) if id(node) in prose else text)
    return texts


def library_names(code: str) -> set[str]:
    """Dotted names of crawlerlib the code refers to: ``planning.value_iteration``, ``hpo.fit_saturation``."""
    tree = _parse(code)
    if tree is None:
        return set()
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "crawlerlib":
            for alias in node.names:
                aliases[alias.asname or alias.name] = f"{node.module}.{alias.name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "crawlerlib":
                    aliases[alias.asname or alias.name] = alias.name
    names = set(aliases.values())
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            chain, value = [node.attr], node.value
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id in aliases:
                names.add(".".join([aliases[value.id]] + chain[::-1]))
    return names


def resolve(dotted: str):
    """The object a dotted name of crawlerlib names (``crawlerlib.`` may be left out), or None."""
    from crawlerlib.course.exercises.base import resolve as library_resolve

    return library_resolve(dotted)


def mentions(text: str, dotted: str, own: str = "") -> bool:
    """Whether ``text`` names the library function ``dotted``: as an attribute (``planning.value_iteration``),
    in an import, or in inline code; ``own``, the name of the student's function, is not the library's
    even where they are spelled alike (2.2's ``encode``)."""
    last = _last_name(dotted)
    if re.search(rf"\.{re.escape(last)}\b", text) or re.search(rf"import[^\n]*\b{re.escape(last)}\b", text):
        return True
    return last != own and bool(re.search(rf"`{re.escape(last)}[`(]", text))


def docstring(obj) -> str:
    try:
        return inspect.getdoc(obj) or ""
    except Exception:
        return ""


# ---------------------------------------------------------------- the scan

CHECK = re.compile(r'exercises\.check\("(A?[\d.]+)",\s*(\w+)\)')
REGION = re.compile(r"# BEGIN SOLUTION\n(.*?)# END SOLUTION", re.S)


@dataclass
class Found:
    exercise: str
    what: str
    where: str

    def __str__(self) -> str:
        return f"exercise {self.exercise}: {self.what} in {self.where}"


def solutions(instructor_cells) -> dict:
    """{exercise id: its solution's code} from an instructor notebook's cells."""
    found, pending = {}, None
    for cell in instructor_cells:
        tags = cell.metadata.get("tags", [])
        if "exercise" in tags:
            pending = cell.source
        elif "check" in tags:
            found[CHECK.search(cell.source).group(1)] = "\n".join(textwrap.dedent(r) for r in REGION.findall(pending))
    return found


def scan(instructor_cells, student_cells, specs: dict) -> list[Found]:
    """Every giveaway of the exercises of one notebook on its student page. ``specs`` maps an exercise id
    to its :class:`~crawlerlib.course.exercises.Exercise` (its hint, answer_in and other forms)."""
    found = []
    for exercise, solution in solutions(instructor_cells).items():
        spec = specs[exercise]
        answer = "\n".join([solution, *spec.forms])
        lines, shapes, calls = code_lines(solution), formulas(answer), answer_calls(solution)
        check_at = next(k for k, c in enumerate(student_cells)
                        if "check" in c.metadata.get("tags", []) and f'"{exercise}"' in c.source)
        places = []   # (where, code or None, texts)
        for k, cell in enumerate(student_cells):
            where = f"cell {k} ({'before' if k < check_at else 'after'} the check)"
            if cell.cell_type == "code":
                places.append((where, cell.source, code_texts(cell.source)))
            else:
                places.append((where, markdown_code(cell.source), [markdown_code(cell.source)]))
        places.append(("the hint", None, [spec.hint]))
        names = set().union(*(library_names(c.source) for c in student_cells[:check_at] if c.cell_type == "code"))
        for name in sorted(names):
            doc = docstring(resolve(name))
            if doc:
                places.append((f"the docstring of {name}, named before the check", None, [doc]))
        for where, code, texts in places:
            flat = re.sub(r"\s+", "", code or "") + "".join(re.sub(r"\s+", "", t) for t in texts)
            for line in sorted(lines):
                if line in flat:
                    found.append(Found(exercise, f"the solution's line {line!r}", where))
            page = formulas(code or "", min_size=1)
            page_shapes = {f.shape for f in page if f.size >= MIN_SIZE}
            page_literals = {f.literal for f in page}
            for f in shapes + calls:
                hit = f.literal in page_literals or (f.size >= MIN_SIZE and f.shape in page_shapes)
                if hit or any(text_has(t, f) for t in texts if f.size >= MIN_LITERAL) \
                        or (f in calls and any(text_names_call(t, f) for t in texts)):
                    found.append(Found(exercise, f"the answer's formula {f.source!r}", where))
        own = re.match(r"\w+", spec.signature).group(0)
        for k, cell in enumerate(student_cells[:check_at]):
            for name in spec.answer_in:
                if mentions(cell.source, name, own):
                    found.append(Found(exercise, f"the library's answer {name}", f"cell {k}, before the check"))
        for name in spec.answer_in:
            if mentions(spec.hint, name) or _last_name(name) in spec.hint:
                found.append(Found(exercise, f"the library's answer {name}", "the hint"))
    return found


def _last_name(dotted: str) -> str:
    """The name a page would use for a library function: ``Saturation`` for ``hpo.fits.Saturation.__call__``."""
    parts = [p for p in dotted.split(".") if not p.startswith("__")]
    return parts[-1]
