cores: 2
printshellcmds: true
rerun-incomplete: true
# greedy job selection: the ILP scheduler costs time at every step and gains nothing for independent runs
scheduler: greedy
