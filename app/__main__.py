from labpanel.app.cli import main

raise SystemExit(main())
