"""Stage 6 -- bench, above study and below the command line: the reports of ``ancfgen bench``, each a module
with ``main(argv) -> int`` that writes one page of docs/benchmarks/ -- ``workprecision`` (with
``workprecision_common``, ``workprecision_sweeps`` and the pendulum models of ``pendulum``), ``roofline``,
``hard_cases``, ``strategies`` and ``specializations``; ``timing`` holds the kernel timing calls they share,
``common`` the flags, the machine header and the output folder. They time the whole pipeline, the derivation
included, so like the command line they may import symbolic/; nothing in the runtime imports them. Exudyn (the
optional ``bench`` extra) is imported where present; every module imports without it."""
