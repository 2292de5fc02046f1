# Evaluations per second against ground actions, one series per
# configuration of benches/states_per_second.sh's CSV.
#   gnuplot -e "data='sps.csv'" benches/scaling.gp > out.svg
if (!exists("data")) data = 'sps.csv'
set terminal svg size 720,440 dynamic font "sans,11"
set datafile separator ","
set logscale xy
set xlabel "ground actions"
set ylabel "evaluated states per second"
set key top right
set grid
configs = system("tail -n +2 '".data."' | cut -d, -f4 | sort -u | tr '\n' ' '")
plot for [c in configs] data using ((strcol(4) eq c && $9 > 0) ? $5 : 1/0):9 \
    with points pointsize 1 title c
