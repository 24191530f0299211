"""``python -m truckdrone``: the command line."""

from truckdrone.cli.main import main

raise SystemExit(main())
