set terminal pngcairo size 1520,700
set output 'docs/images/benchmark-set.png'
$d_flagship_auto << EOD
0.0835378 0.0413281 0.01
0.0839985 0.0418156 0.001
0.145026 0.0339685 0.0001
0.368922 0.00786727 1e-05
0.37418 0.00464528 1e-06
0.515778 0.000448421 1e-07
0.523165 6.82474e-05 1e-08
EOD
$d_flagship_rk_merson << EOD
0.744486 0.295178 0.0001
0.803209 0.0255632 1e-05
0.746122 0.00269974 1e-06
0.747211 0.000514618 1e-07
0.726216 7.06355e-05 1e-08
EOD
$d_flagship_rk3 << EOD
0.789477 0.481267 0.001
0.790014 0.0418498 0.0001
0.798301 0.00519233 1e-05
0.798037 0.00109112 1e-06
0.753603 0.000766779 1e-07
0.894796 0.000184949 1e-08
EOD
$d_flagship_rk_feldberg << EOD
1.15515 12.2442 0.01
1.21207 2.799 0.001
1.23842 0.433461 0.0001
1.17161 0.0320548 1e-05
1.16438 0.00228314 1e-06
1.16259 0.000248834 1e-07
1.16499 5.67485e-05 1e-08
EOD
$d_flagship_cpodes << EOD
0.139077 0.0299729 0.01
1.4427 0.234068 0.0001
1.48509 0.0198307 1e-05
1.4544 0.00206706 1e-06
1.49907 0.000211742 1e-07
1.44408 5.64795e-05 1e-08
EOD
$d_flagship_generalized_alpha << EOD
0.0869096 1.73434 0.01
0.0805079 0.255995 0.001
0.0786721 0.0421636 0.0001
0.0794648 0.0418366 1e-05
0.1339 0.0354785 1e-06
0.263072 0.0203366 1e-07
0.583847 0.0116339 1e-08
EOD
$d_spinup_auto << EOD
0.0591407 0.479894 0.01
0.0653464 0.142938 0.001
0.0869074 0.0342041 0.0001
0.133128 0.00777608 1e-05
0.284787 0.000128817 1e-06
0.288736 1.044e-05 1e-07
0.316652 3.19378e-06 1e-08
EOD
$d_spinup_rk_merson << EOD
0.445462 2.59618 0.01
0.438676 0.209595 0.001
0.373425 0.00737839 0.0001
0.511307 0.00380245 1e-05
0.404845 0.000220361 1e-06
0.360884 6.22415e-06 1e-07
0.329589 3.40283e-06 1e-08
EOD
$d_spinup_rk3 << EOD
0.352221 0.195499 0.01
0.353568 0.00382901 0.001
0.352747 0.000319618 0.0001
0.351652 0.000131235 1e-05
0.354474 0.000127715 1e-06
0.338089 8.4349e-05 1e-07
0.564089 9.49586e-06 1e-08
EOD
$d_spinup_rk_feldberg << EOD
0.488689 9.51599 0.01
0.853073 4.56202 0.001
0.965215 0.421671 0.0001
0.738253 0.0212186 1e-05
0.700286 0.00178053 1e-06
0.993516 0.000460459 1e-07
0.954502 4.28276e-05 1e-08
EOD
$d_spinup_cpodes << EOD
0.161019 0.720385 0.01
0.169362 1.18193 0.001
1.36927 1.11246 0.0001
0.527382 0.00409366 1e-05
0.521501 0.000406852 1e-06
0.603737 3.22947e-05 1e-07
0.629054 1.94026e-06 1e-08
EOD
$d_spinup_verlet << EOD
1.52802 12.4804 0.01
0.492601 0.1471 0.001
0.431278 0.0210987 0.0001
0.423255 0.00266462 1e-05
0.422671 0.00140091 1e-06
0.355728 0.00163988 1e-07
0.48947 0.000260734 1e-08
EOD
$d_spinup_generalized_alpha << EOD
0.0573095 1.60362 0.01
0.0490937 0.729313 0.001
0.050444 0.47702 0.0001
0.059521 0.147004 1e-05
0.0805401 0.0350497 1e-06
0.120056 0.00813895 1e-07
0.204422 0.00185033 1e-08
EOD
$d_swing_auto << EOD
0.0586784 1.20656 0.01
0.123937 0.155805 0.001
0.140289 0.0879774 0.0001
0.512067 0.0350732 1e-05
0.743487 0.00526768 1e-06
1.06536 0.000964535 1e-07
1.69666 0.000135226 1e-08
EOD
$d_swing_rk_merson << EOD
0.228218 1.30537 0.01
0.165854 0.102422 0.001
0.152552 0.086141 0.0001
0.503128 0.0314303 1e-05
0.724847 0.00462776 1e-06
1.01717 0.000856978 1e-07
1.6228 0.00012008 1e-08
EOD
$d_swing_rk3 << EOD
0.168585 0.106336 0.01
0.235838 0.0972663 0.001
0.392976 0.0596095 0.0001
1.30372 0.00936197 1e-05
2.73659 0.00103221 1e-06
5.57854 0.000117163 1e-07
11.6769 1.35395e-05 1e-08
EOD
$d_swing_rk_feldberg << EOD
0.268511 3.77498 0.01
0.483199 2.67752 0.001
0.52082 0.23914 0.0001
0.63829 0.03297 1e-05
0.935393 0.00552318 1e-06
2.16775 0.000900658 1e-07
3.57522 0.000134513 1e-08
EOD
$d_swing_cpodes << EOD
0.961666 359.925 0.01
0.577584 0.265705 0.001
0.561254 0.0617339 0.0001
0.861779 0.0217027 1e-05
1.16762 0.00420293 1e-06
0.921077 0.000761982 1e-07
1.39912 0.000110612 1e-08
EOD
$d_swing_verlet << EOD
1.83578 56.2723 0.01
0.268779 0.316757 0.001
0.251944 0.160854 0.0001
0.390451 0.122076 1e-05
0.837784 0.0672952 1e-06
2.00778 0.0203284 1e-07
4.16593 0.00326129 1e-08
EOD
$d_swing_generalized_alpha << EOD
0.0395981 5.77876 0.01
0.0471902 4.48158 0.001
0.115526 0.538416 0.0001
0.350316 0.145573 1e-05
0.602429 0.0937728 1e-06
1.16265 0.0939415 1e-07
2.31103 0.0287139 1e-08
EOD
$d_fold_auto << EOD
0.0447426 0.768418 0.01
0.0942139 0.152696 0.001
0.111861 0.0804043 0.0001
0.404906 0.0294902 1e-05
0.609126 0.00439766 1e-06
0.884724 0.000780435 1e-07
1.38116 0.000114678 1e-08
EOD
$d_fold_rk_merson << EOD
0.139735 0.48007 0.01
0.136046 0.102933 0.001
0.12749 0.0791902 0.0001
0.389503 0.0276481 1e-05
0.585874 0.00391558 1e-06
0.84492 0.000691719 1e-07
1.33041 0.000100706 1e-08
EOD
$d_fold_rk3 << EOD
0.133366 0.102238 0.01
0.202889 0.0937276 0.001
0.352679 0.0540325 0.0001
1.07072 0.00818362 1e-05
2.27101 0.00087653 1e-06
4.59689 9.93943e-05 1e-07
9.63046 1.17059e-05 1e-08
EOD
$d_fold_rk_feldberg << EOD
0.247789 5.40003 0.01
0.377568 1.84638 0.001
0.410289 0.204235 0.0001
0.520846 0.0263687 1e-05
0.679529 0.00442843 1e-06
1.03546 0.000668494 1e-07
1.58823 0.000105951 1e-08
EOD
$d_fold_cpodes << EOD
0.473297 338.592 0.01
0.270663 0.22754 0.001
0.28106 0.0715765 0.0001
0.409714 0.0189872 1e-05
0.55952 0.00354089 1e-06
0.77557 0.000630237 1e-07
1.15301 9.60977e-05 1e-08
EOD
$d_fold_verlet << EOD
1.11093 42.7191 0.01
0.225784 0.388471 0.001
0.214118 0.152552 0.0001
0.32184 0.107014 1e-05
0.717168 0.0667667 1e-06
1.6369 0.0180544 1e-07
3.4336 0.00281141 1e-08
EOD
$d_fold_generalized_alpha << EOD
0.0245923 4.85598 0.01
0.0337821 2.77534 0.001
0.0926877 0.348897 0.0001
0.237812 0.131803 1e-05
0.39711 0.0970897 1e-06
0.748984 0.0817215 1e-07
1.48223 0.0224368 1e-08
EOD
$d_lift_auto << EOD
0.0116593 0.854532 0.01
0.0163602 0.172366 0.001
0.0286398 0.0358882 0.0001
0.04159 0.0106296 1e-05
0.0573499 0.00174584 1e-06
0.0779737 0.00033316 1e-07
0.111882 5.09873e-05 1e-08
EOD
$d_lift_rk_merson << EOD
0.0625961 0.0838106 0.01
0.0324947 0.0477811 0.001
0.040251 0.0390196 0.0001
0.0397867 0.010419 1e-05
0.0550488 0.00160084 1e-06
0.072622 0.000319256 1e-07
0.106105 4.99303e-05 1e-08
EOD
$d_lift_rk3 << EOD
0.0342092 0.0669995 0.01
0.034069 0.0505026 0.001
0.0360534 0.0315318 0.0001
0.075483 0.00412499 1e-05
0.144342 0.000474193 1e-06
0.275729 5.37716e-05 1e-07
0.566104 5.85943e-06 1e-08
EOD
$d_lift_rk_feldberg << EOD
0.0409726 0.506748 0.01
0.0405147 0.0970629 0.001
0.0372848 0.0997834 0.0001
0.0457875 0.0137822 1e-05
0.0647516 0.00190838 1e-06
0.0865019 0.00031114 1e-07
0.126392 5.44813e-05 1e-08
EOD
$d_lift_cpodes << EOD
0.0142316 5.61664 0.01
0.0192184 0.632684 0.001
0.0416948 0.0564431 0.0001
0.0416296 0.00676043 1e-05
0.0513298 0.00118687 1e-06
0.0656849 0.000238628 1e-07
0.0893685 3.84817e-05 1e-08
EOD
$d_lift_verlet << EOD
0.0373656 4.28345 0.01
0.0377187 0.240354 0.001
0.0389183 0.0962385 0.0001
0.0371133 0.0828836 1e-05
0.0656658 0.0224807 1e-06
0.12141 0.00476679 1e-07
0.244406 0.000958731 1e-08
EOD
$d_lift_generalized_alpha << EOD
0.00422536 11.189 0.01
0.00576958 4.95217 0.001
0.00901298 1.10029 0.0001
0.0172048 0.211314 1e-05
0.032606 0.0735732 1e-06
0.0638795 0.0196291 1e-07
0.132297 0.00431525 1e-08
EOD
$d_spinning_auto << EOD
0.0620276 3.15917 0.01
0.0723722 0.743941 0.001
0.0949338 0.123107 0.0001
0.140718 0.0196225 1e-05
0.210085 0.0032107 1e-06
0.321158 0.000502961 1e-07
0.497854 7.72945e-05 1e-08
EOD
$d_spinning_rk_merson << EOD
0.080395 2.3651 0.01
0.0817677 0.587945 0.001
0.101598 0.101868 0.0001
0.139864 0.0171042 1e-05
0.202193 0.00275241 1e-06
0.308343 0.000418752 1e-07
0.470711 6.4414e-05 1e-08
EOD
$d_spinning_rk3 << EOD
0.0797195 2.62966 0.01
0.109793 0.356039 0.001
0.186151 0.0643155 0.0001
0.368844 0.00687736 1e-05
0.745526 0.000717264 1e-06
1.54008 7.50247e-05 1e-07
3.26522 7.86263e-06 1e-08
EOD
$d_spinning_rk_feldberg << EOD
0.0874918 6.04071 0.01
0.113347 0.697717 0.001
0.132315 0.125354 0.0001
0.170665 0.0211295 1e-05
0.237419 0.00343132 1e-06
0.346128 0.000548598 1e-07
0.517264 9.12058e-05 1e-08
EOD
$d_spinning_cpodes << EOD
0.381967 2.97361 0.01
1.95771 1.08943 0.001
12.4889 1.02859 0.0001
28.8731 0.0107805 1e-05
35.5291 0.00156181 1e-06
EOD
$d_spinning_verlet << EOD
0.308227 19.8865 0.01
0.151441 4.9707 0.001
0.146601 1.88088 0.0001
0.179981 0.489265 1e-05
0.305347 0.10265 1e-06
0.600705 0.0202362 1e-07
1.22579 0.00407145 1e-08
EOD
$d_spinning_generalized_alpha << EOD
0.0355113 18.6246 0.01
0.0410591 11.2762 0.001
0.0638251 5.39271 0.0001
0.107238 1.74702 1e-05
0.186377 0.4508 1e-06
0.257134 0.10478 1e-07
0.504223 0.0231429 1e-08
EOD
$d_pendulum_auto << EOD
0.237471 19.0411 0.01
0.228108 4.30911 0.001
0.289931 1.10776 0.0001
0.446808 0.0656811 1e-05
0.743189 0.00629593 1e-06
1.21418 0.000861908 1e-07
2.07012 0.000130696 1e-08
EOD
$d_pendulum_rk_merson << EOD
0.32274 35.6778 0.01
0.293903 7.0981 0.001
0.304087 0.34636 0.0001
0.455748 0.0315653 1e-05
0.731125 0.00338118 1e-06
1.14865 0.000389845 1e-07
1.9389 7.08324e-05 1e-08
EOD
$d_pendulum_rk3 << EOD
0.302705 18.2045 0.01
0.368991 2.06165 0.001
0.677068 0.177384 0.0001
1.33433 0.0342112 1e-05
2.77756 0.00568018 1e-06
5.91959 0.000586788 1e-07
12.7054 5.62742e-05 1e-08
EOD
$d_pendulum_rk_feldberg << EOD
0.878999 36.18 0.01
1.04487 25.1692 0.001
0.53335 0.226233 0.0001
0.768746 0.0370566 1e-05
0.983842 0.00277734 1e-06
1.02896 0.00140322 1e-07
1.54028 0.000312076 1e-08
EOD
$d_pendulum_cpodes << EOD
7.68406 47.8054 0.01
4.77735 33.3985 0.001
20.0531 11.1884 0.0001
6.93581 3.35183 1e-05
EOD
$d_pendulum_verlet << EOD
3.64793 44.9409 0.001
1.92839 25.1428 0.0001
0.629397 4.1561 1e-05
1.12968 3.54354 1e-06
2.31576 0.837542 1e-07
4.85923 0.197779 1e-08
EOD
$d_pendulum_generalized_alpha << EOD
0.326509 69.8374 0.01
0.343863 55.1458 0.001
0.295351 18.7134 0.0001
0.499497 4.53997 1e-05
0.896991 1.39567 1e-06
1.7136 0.332212 1e-07
3.54654 0.0725053 1e-08
EOD
set multiplot layout 2,4 title 'flexfold benchmark set: tip RMS error against wall time'
set logscale xy
set grid
set key top right font ',8'
set format y '%g'
set xlabel 'wall time [s]'
set ylabel 'RMS error, % of peak'
set title 'flagship'
plot $d_flagship_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_flagship_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_flagship_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_flagship_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_flagship_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_flagship_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'spinup'
plot $d_spinup_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_spinup_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_spinup_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_spinup_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_spinup_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_spinup_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_spinup_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'swing'
plot $d_swing_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_swing_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_swing_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_swing_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_swing_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_swing_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_swing_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'fold'
plot $d_fold_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_fold_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_fold_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_fold_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_fold_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_fold_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_fold_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'lift'
plot $d_lift_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_lift_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_lift_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_lift_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_lift_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_lift_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_lift_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'spinning'
plot $d_spinning_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_spinning_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_spinning_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_spinning_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_spinning_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_spinning_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_spinning_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
set title 'pendulum'
plot $d_pendulum_auto using 1:2 with linespoints lt 2 pt 7 ps 0.6 title 'auto', $d_pendulum_rk_merson using 1:2 with linespoints lt 1 pt 7 ps 0.6 title 'rk-merson', $d_pendulum_rk3 using 1:2 with linespoints lt 3 pt 7 ps 0.6 title 'rk3', $d_pendulum_rk_feldberg using 1:2 with linespoints lt 4 pt 7 ps 0.6 title 'rk-feldberg', $d_pendulum_cpodes using 1:2 with linespoints lt 5 pt 7 ps 0.6 title 'cpodes', $d_pendulum_verlet using 1:2 with linespoints lt 6 pt 7 ps 0.6 title 'verlet', $d_pendulum_generalized_alpha using 1:2 with linespoints lt 7 pt 7 ps 0.6 title 'generalized-alpha'
unset multiplot

set output
