"""What is built on the whole library: retargeting a kick to another robot (:mod:`.retarget`),
the kick search (:mod:`.tune`), the export of a kick's motion in every format
(:mod:`.export`) and the core's benchmarks (:mod:`.bench`, ``kick-designer bench``).

May import: every package of ``designer`` but the command line (:mod:`designer.commands`,
:mod:`designer.cli`, which import these)."""
