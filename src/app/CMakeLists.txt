# the panonav program
