import sys

from launchtraj.cli import main

sys.exit(main())
