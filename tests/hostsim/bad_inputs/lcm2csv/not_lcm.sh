# lcm2csv: a text file that is not an LCM log (exit 0, no word): refused
want_exit=1
want_err='bytes that are not an LCM event'
echo "hello, not a log" > "$w/x.lcm"
run lcm2csv -c HC_TRUTH "$w/x.lcm"
