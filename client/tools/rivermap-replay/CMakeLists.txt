# rivermap-replay: a pass folder's captures and GNSS log played as live sensor streams (UDP, pty), paced in real
# time, with optional faults; for running and testing the onboard client without a boat.
rivermap_program(rivermap-replay SOURCES main.cpp DEPS rivermap::replay CLI11::CLI11)
