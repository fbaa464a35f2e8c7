from anyskill_cli.cli import main

raise SystemExit(main())
