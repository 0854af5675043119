"""python -m vbi: the same as the `vbi` command."""
import sys

from .cli import main

sys.exit(main())
