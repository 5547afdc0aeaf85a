from vxp.cli import main

raise SystemExit(main())
