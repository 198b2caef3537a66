"""`python -m labpanel`: the same command line as the `labpanel` console script."""

from labpanel.app.cli import main

raise SystemExit(main())
