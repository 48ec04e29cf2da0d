"""The README's contract: two quick-start commands, CI runs the test one, docs match code."""

from pathlib import Path
import re

import pytest

REPO = Path(__file__).resolve().parent.parent
README = (REPO / 'README.md').read_text()


def _shell_blocks(text):
    return re.findall(r'```(?:bash|sh|shell|console)\n(.*?)```', text, flags=re.S)


def test_quick_start_is_exactly_two_commands_and_ci_runs_the_test_one():
    quick = README.split('## Quick start', 1)[1].split('\n## ', 1)[0]
    cmds = [line.strip() for block in _shell_blocks(quick) for line in block.splitlines()
            if line.strip() and not line.strip().startswith('#')]
    assert cmds == ['make run', 'make test']
    ci = (REPO / '.ci' / 'run').read_text()
    assert re.search(r'^make test$', ci, flags=re.M)


def test_node_reference_is_generated_from_the_code():
    pytest.importorskip('rclpy')
    from crane_ehs.docgen import update_readme

    assert update_readme(REPO / 'README.md', check=True), (
        'README node reference is stale: run python -m crane_ehs.docgen README.md')


def test_every_documented_subcommand_exists():
    from crane_ehs.cli import COMMANDS

    names = {n for n, _ in COMMANDS}
    used = set(re.findall(r'crane-ehs ([a-z][a-z-]+)', README)) - {'command'}
    assert used <= names, used - names
    for name, module in COMMANDS:
        path = REPO / (module.replace('.', '/') + '.py')
        assert path.is_file(), f'{name}: {path} missing'


def test_harness_example_in_the_readme_runs():
    """The README's harness example is real code: run it with the real fixture."""
    pytest.importorskip('rclpy')
    from crane_ehs.testing import Graph

    block = README.split('## Testing your own nodes against ours', 1)[1]
    code = re.search(r'```python\n(.*?)```', block, flags=re.S).group(1)
    scope: dict = {}
    exec(compile(code, 'README.md', 'exec'), scope)  # noqa: S102 - our own documentation
    with Graph() as g:
        scope['test_my_encoder_drives_the_harvester'](g)
