# canbudget: a classic CAN bitrate of 2 Mbit/s (accepted): over ISO 11898's 1 Mbit/s
want_exit=2
want_err='--bitrate: expected a classic CAN bitrate'
run canbudget --bitrate 2e6
