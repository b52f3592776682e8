"""The bisection ("Python") method of the study on Debian's LIGGGHTS:
fiber model, input decks, a long-lived ctypes worker, bisection and DOE."""
