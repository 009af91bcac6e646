"""The Jinja2 templates of the kernels, headers, bindings and generated Python modules (installed as
``ancfgen.templates``; read by ``ancfgen.symbolic.emit``)."""
