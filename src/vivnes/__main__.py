import sys

from vivnes.pipeline.checkout import checkout_warning
from .cli import main

if (warning := checkout_warning()) is not None:
    print(warning, file=sys.stderr)
sys.exit(main())
