"""Subcommands of ``agr``: each module defines ``register(subparsers)``.

``register`` adds one subparser and sets ``handler`` (a function taking the parsed
arguments and returning an exit status) with ``parser.set_defaults(handler=...)``.
"""
