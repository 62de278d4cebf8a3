# Prints FILE, so that a test can match its content with PASS_REGULAR_EXPRESSION.
file(READ "${FILE}" content)
message("${content}")
