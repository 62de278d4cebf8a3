# (filled in by the program's owner)
