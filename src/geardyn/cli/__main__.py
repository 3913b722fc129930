"""``python -m geardyn.cli``, as the old single-module cli.py allowed."""

from geardyn.cli import main

# guarded: worker processes started by "spawn" (campbell --workers) import this module again
if __name__ == "__main__":  # pragma: no cover
    main()
