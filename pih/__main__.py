"""`python -m pih` is the `pih` command."""

from pih.cli import main

main()
