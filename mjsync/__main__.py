import sys

from mjsync.cli import main

sys.exit(main())
