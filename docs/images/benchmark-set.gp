set terminal pngcairo size 1520,700
set output 'docs/images/benchmark-set.png'
$d_flagship_rk_merson << EOD
1.20034 0.295178 0.0001
1.20098 0.0255632 1e-05
1.21246 0.00269974 1e-06
1.29951 0.000514618 1e-07
1.16664 7.06355e-05 1e-08
EOD
$d_flagship_rk3 << EOD
1.24975 0.0418498 0.0001
1.2687 0.00519233 1e-05
1.27942 0.00109112 1e-06
1.20865 0.000766779 1e-07
1.40133 0.000184949 1e-08
EOD
$d_flagship_rk_feldberg << EOD
1.96508 0.433461 0.0001
1.84689 0.0320548 1e-05
1.81324 0.00228314 1e-06
1.86018 0.000248834 1e-07
1.84395 5.67485e-05 1e-08
EOD
$d_flagship_cpodes << EOD
2.2541 0.234068 0.0001
2.3523 0.0198307 1e-05
2.25653 0.00206706 1e-06
2.31525 0.000211742 1e-07
2.22682 5.64795e-05 1e-08
EOD
$d_flagship_generalized_alpha << EOD
0.122 0.0421636 0.0001
0.121291 0.0418366 1e-05
0.205141 0.0354785 1e-06
0.413302 0.0203366 1e-07
0.905922 0.0116339 1e-08
EOD
$d_spinup_rk_merson << EOD
0.582981 0.00737839 0.0001
0.804327 0.00380245 1e-05
0.636228 0.000220361 1e-06
0.568099 6.22415e-06 1e-07
0.517539 3.40283e-06 1e-08
EOD
$d_spinup_rk3 << EOD
0.55192 0.000319618 0.0001
0.553692 0.000131235 1e-05
0.554559 0.000127715 1e-06
0.530793 8.4349e-05 1e-07
0.885496 9.49586e-06 1e-08
EOD
$d_spinup_rk_feldberg << EOD
1.50015 0.421671 0.0001
1.1664 0.0212186 1e-05
1.09859 0.00178053 1e-06
1.52889 0.000460459 1e-07
1.49665 4.28276e-05 1e-08
EOD
$d_spinup_cpodes << EOD
1.52907 1.11246 0.0001
0.550606 0.00409366 1e-05
0.547236 0.000406852 1e-06
0.614794 3.22947e-05 1e-07
0.644422 1.94026e-06 1e-08
EOD
$d_spinup_verlet << EOD
0.444235 0.0210987 0.0001
0.428848 0.00266462 1e-05
0.430032 0.00140091 1e-06
0.370431 0.00163988 1e-07
0.534844 0.000260734 1e-08
EOD
$d_spinup_generalized_alpha << EOD
0.0506476 0.47702 0.0001
0.0597718 0.147004 1e-05
0.114581 0.0350497 1e-06
0.123045 0.00813895 1e-07
0.213969 0.00185033 1e-08
EOD
$d_swing_rk_merson << EOD
0.152352 0.086141 0.0001
0.603897 0.0314303 1e-05
0.971294 0.00462776 1e-06
1.61244 0.000856978 1e-07
2.52885 0.00012008 1e-08
EOD
$d_swing_rk3 << EOD
0.610996 0.0596095 0.0001
2.0249 0.00936197 1e-05
4.02114 0.00103221 1e-06
5.86135 0.000117163 1e-07
12.0969 1.35395e-05 1e-08
EOD
$d_swing_rk_feldberg << EOD
0.541555 0.23914 0.0001
0.665559 0.03297 1e-05
0.877257 0.00552318 1e-06
1.64626 0.000900658 1e-07
3.09723 0.000134513 1e-08
EOD
$d_swing_cpodes << EOD
0.481998 0.0617339 0.0001
0.497364 0.0217027 1e-05
0.740531 0.00420293 1e-06
1.06249 0.000761982 1e-07
2.36903 0.000110612 1e-08
EOD
$d_swing_verlet << EOD
0.409303 0.160854 0.0001
0.630279 0.122076 1e-05
1.33531 0.0672952 1e-06
3.21428 0.0203284 1e-07
6.61768 0.00326129 1e-08
EOD
$d_swing_generalized_alpha << EOD
0.181739 0.538416 0.0001
0.557994 0.145573 1e-05
0.97012 0.0937728 1e-06
1.90047 0.0939415 1e-07
3.91563 0.0287139 1e-08
EOD
$d_fold_rk_merson << EOD
0.209574 0.0791902 0.0001
0.621659 0.0276481 1e-05
0.94932 0.00391558 1e-06
1.41162 0.000691719 1e-07
2.27266 0.000100706 1e-08
EOD
$d_fold_rk3 << EOD
0.558958 0.0540325 0.0001
1.86772 0.00818362 1e-05
3.90383 0.00087653 1e-06
7.63939 9.93943e-05 1e-07
15.5408 1.17059e-05 1e-08
EOD
$d_fold_rk_feldberg << EOD
0.660482 0.204235 0.0001
0.832599 0.0263687 1e-05
1.13335 0.00442843 1e-06
1.69063 0.000668494 1e-07
2.59913 0.000105951 1e-08
EOD
$d_fold_cpodes << EOD
0.441058 0.0715765 0.0001
0.6596 0.0189872 1e-05
0.862177 0.00354089 1e-06
1.24654 0.000630237 1e-07
1.80979 9.60977e-05 1e-08
EOD
$d_fold_verlet << EOD
0.34891 0.152552 0.0001
0.528655 0.107014 1e-05
1.15754 0.0667667 1e-06
2.60029 0.0180544 1e-07
5.58969 0.00281141 1e-08
EOD
$d_fold_generalized_alpha << EOD
0.142638 0.348897 0.0001
0.369486 0.131803 1e-05
0.631628 0.0970897 1e-06
1.19492 0.0817215 1e-07
2.32358 0.0224368 1e-08
EOD
$d_lift_rk_merson << EOD
0.0647338 0.0390196 0.0001
0.0602282 0.010419 1e-05
0.0894591 0.00160084 1e-06
0.111907 0.000319256 1e-07
0.165617 4.99303e-05 1e-08
EOD
$d_lift_rk3 << EOD
0.0528584 0.0315318 0.0001
0.117816 0.00412499 1e-05
0.220076 0.000474193 1e-06
0.430558 5.37716e-05 1e-07
0.877226 5.85943e-06 1e-08
EOD
$d_lift_rk_feldberg << EOD
0.0579429 0.0997834 0.0001
0.0715505 0.0137822 1e-05
0.0981512 0.00190838 1e-06
0.133076 0.00031114 1e-07
0.195679 5.44813e-05 1e-08
EOD
$d_lift_cpodes << EOD
0.0644237 0.0564431 0.0001
0.0611207 0.00676043 1e-05
0.0832523 0.00118687 1e-06
0.107962 0.000238628 1e-07
0.137513 3.84817e-05 1e-08
EOD
$d_lift_verlet << EOD
0.0603936 0.0962385 0.0001
0.0583114 0.0828836 1e-05
0.105215 0.0224807 1e-06
0.197257 0.00476679 1e-07
0.39633 0.000958731 1e-08
EOD
$d_lift_generalized_alpha << EOD
0.0135462 1.10029 0.0001
0.0258406 0.211314 1e-05
0.0515408 0.0735732 1e-06
0.0921159 0.0196291 1e-07
0.205889 0.00431525 1e-08
EOD
$d_spinning_rk_merson << EOD
0.158772 0.101868 0.0001
0.219256 0.0171042 1e-05
0.325016 0.00275241 1e-06
0.494837 0.000418752 1e-07
0.755858 6.4414e-05 1e-08
EOD
$d_spinning_rk3 << EOD
0.299323 0.0643155 0.0001
0.580333 0.00687736 1e-05
1.18259 0.000717264 1e-06
2.4476 7.50247e-05 1e-07
5.12597 7.86263e-06 1e-08
EOD
$d_spinning_rk_feldberg << EOD
0.21087 0.125354 0.0001
0.270692 0.0211295 1e-05
0.374149 0.00343132 1e-06
0.562219 0.000548598 1e-07
0.823536 9.12058e-05 1e-08
EOD
$d_spinning_cpodes << EOD
10.5989 1.02859 0.0001
24.3843 0.0107805 1e-05
32.4276 0.00156181 1e-06
EOD
$d_spinning_verlet << EOD
0.232796 1.88088 0.0001
0.286757 0.489265 1e-05
0.496117 0.10265 1e-06
0.945371 0.0202362 1e-07
1.921 0.00407145 1e-08
EOD
$d_spinning_generalized_alpha << EOD
0.102391 5.39271 0.0001
0.168237 1.74702 1e-05
0.294754 0.4508 1e-06
0.411298 0.10478 1e-07
0.805584 0.0231429 1e-08
EOD
$d_pendulum_rk_merson << EOD
0.43963 0.34636 0.0001
0.721136 0.0315653 1e-05
1.1574 0.00338118 1e-06
1.79606 0.000389845 1e-07
3.01204 7.08324e-05 1e-08
EOD
$d_pendulum_rk3 << EOD
1.04894 0.177384 0.0001
2.14254 0.0342112 1e-05
4.33356 0.00568018 1e-06
9.21465 0.000586788 1e-07
19.8579 5.62742e-05 1e-08
EOD
$d_pendulum_rk_feldberg << EOD
0.845621 0.226233 0.0001
1.20657 0.0370566 1e-05
1.55362 0.00277734 1e-06
1.61993 0.00140322 1e-07
2.44394 0.000312076 1e-08
EOD
$d_pendulum_cpodes << EOD
30.7659 11.1884 0.0001
10.7077 3.35183 1e-05
EOD
$d_pendulum_verlet << EOD
3.00295 25.1428 0.0001
1.01672 4.1561 1e-05
1.83974 3.54354 1e-06
3.78484 0.837542 1e-07
7.5951 0.197779 1e-08
EOD
$d_pendulum_generalized_alpha << EOD
0.466101 18.7134 0.0001
0.788459 4.53997 1e-05
1.4469 1.39567 1e-06
2.69654 0.332212 1e-07
5.56662 0.0725053 1e-08
EOD
set multiplot layout 2,4 title 'flexfold benchmark set: tip RMS error against wall time'
set logscale xy
set grid
set key top right font ',8'
set format y '%g'
set xlabel 'wall time [s]'
set ylabel 'RMS error, % of peak'
set title 'flagship'
plot $d_flagship_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_flagship_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_flagship_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_flagship_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_flagship_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'spinup'
plot $d_spinup_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_spinup_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_spinup_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_spinup_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_spinup_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_spinup_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'swing'
plot $d_swing_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_swing_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_swing_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_swing_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_swing_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_swing_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'fold'
plot $d_fold_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_fold_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_fold_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_fold_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_fold_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_fold_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'lift'
plot $d_lift_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_lift_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_lift_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_lift_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_lift_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_lift_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'spinning'
plot $d_spinning_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_spinning_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_spinning_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_spinning_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_spinning_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_spinning_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
set title 'pendulum'
plot $d_pendulum_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_pendulum_rk3 using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'rk3', $d_pendulum_rk_feldberg using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk-feldberg', $d_pendulum_cpodes using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'cpodes', $d_pendulum_verlet using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'verlet', $d_pendulum_generalized_alpha using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'generalized-alpha'
unset multiplot

set output
