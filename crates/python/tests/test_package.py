"""The package as a user meets it: the stubs match the module, and the
README's Python example runs."""

import ast
import pathlib
import re
import subprocess
import sys

import hgpp

STUBS = pathlib.Path(hgpp.__file__).with_name("__init__.pyi")


def test_the_package_ships_its_stubs_and_py_typed():
    assert STUBS.exists() and STUBS.with_name("py.typed").exists()


def test_the_stubs_name_what_the_module_has():
    tree = ast.parse(STUBS.read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert stubbed == set(hgpp.__all__)
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        for member in cls.body:
            if isinstance(member, ast.FunctionDef) and not member.name.startswith("__"):
                assert hasattr(getattr(hgpp, cls.name), member.name), f"{cls.name}.{member.name}"
    # And the other way round: every public member is in the stubs.
    for name in ("Scene", "Plan", "Certificate", "Ranking"):
        cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == name)
        in_stub = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)}
        public = {m for m in dir(getattr(hgpp, name)) if not m.startswith("_")}
        assert public <= in_stub, public - in_stub
    for error in ("SceneError", "InputError", "QueryError", "PlannerError", "ConfigurationError", "AssemblyError"):
        assert issubclass(getattr(hgpp, error), hgpp.HgppError)


def test_the_readme_example_runs(root):
    readme = (root / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    blocks = [b for b in blocks if "import hgpp" in b]
    assert blocks, "README.md has a Python example of the package"
    example = blocks[0]
    assert len(example.strip().splitlines()) <= 12
    out = subprocess.run([sys.executable, "-c", example], cwd=root, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "certified" in out.stdout
