"""Flight control laws on the first-order model: the LQR regulator of Eq. (18) (`lqr`)."""
