"""Subcommands of the kick-designer command line, one module each, named after its command:
``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int`` (:mod:`designer.cli`).

May import: any of ``designer``, and ``server`` (``serve``, ``meshes``) inside ``run``. At
module level only what every ``--help`` needs (the standard library, :mod:`designer.errors`,
:mod:`designer.files`, :mod:`designer.kick.io`, the sibling commands): ``designer.cli`` loads
every subcommand's module to list it, and a subcommand loads the rest in ``add_arguments`` or
``run``, so that a command pays only for what it runs."""
