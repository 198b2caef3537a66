"""Plant models with closed-form results, for examples and for checking simulations."""
