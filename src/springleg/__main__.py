"""``python -m springleg``: the command line."""

from springleg.cli import main

raise SystemExit(main())
