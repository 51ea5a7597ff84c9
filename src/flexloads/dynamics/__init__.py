"""Flight dynamics: the nonlinear equations of motion, trim, linearization, the gust inputs
of the linear model and its modal reduction (maths only: no files, no control laws)."""
