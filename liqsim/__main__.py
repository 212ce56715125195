"""`python -m liqsim` runs the command line."""

from liqsim.cli import app

app()
