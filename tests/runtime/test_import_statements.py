"""The fingerprint's import scan (railtrack.runtime.code_fingerprint.import_statements) finds what ast.walk finds:
on every module of the package and on a module with imports at every nesting a statement allows."""

from __future__ import annotations

import ast
import textwrap

from railtrack.runtime.code_fingerprint import PACKAGE, import_statements

NESTED = textwrap.dedent(
    """
    import a
    def f():
        from b import c
        class K:
            import d
            def g(self):
                if x:
                    import e
                elif y:
                    import f2
                else:
                    from . import h
    for i in j:
        import k
    else:
        import l
    while m:
        import n
    with o:
        import p
    try:
        import q
    except E:
        import r
    else:
        import s
    finally:
        import t
    match u:
        case 1:
            import v
    async def w():
        async with x:
            import y
        async for z in zz:
            import aa
    lambda: __import__("not_a_statement")
    """
)


def _by_walk(tree):
    return sorted(ast.dump(n) for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom)))


def test_nested_imports_are_found():
    tree = ast.parse(NESTED)
    found = sorted(ast.dump(n) for n in import_statements(tree))
    assert found == _by_walk(tree)
    assert len(found) == 17  # one per import line above


def test_every_package_module_scans_as_by_ast_walk():
    files = sorted(PACKAGE.rglob("*.py"))
    assert len(files) > 50
    for path in files:
        tree = ast.parse(path.read_text(), str(path))
        assert sorted(ast.dump(n) for n in import_statements(tree)) == _by_walk(tree), path


def test_the_solver_stage_does_not_depend_on_the_analysis_code():
    """An edit to the design analysis (doe/, study/models.py) must not rerun every solver run (common.smk SOLVER_CODE)."""
    from railtrack.runtime.code_fingerprint import package_files

    names = {str(f.relative_to(PACKAGE)) for f in package_files("study/run_jobs.py", "model", "track", "dynamics")}
    assert "study/run_jobs.py" in names and "dynamics/periodic.py" in names
    assert not {n for n in names if n.startswith("doe/") or n in ("study/models.py", "study/design_study.py")}
