set terminal pngcairo size 1520,700
set output 'docs/images/benchmark-set.png'
$d_flagship_auto << EOD
0.156919 0.0367984 0.0001
0.302554 0.0203269 1e-05
0.604909 0.00875063 1e-06
0.938879 0.000281539 1e-07
0.765742 9.70763e-05 1e-08
EOD
$d_flagship_rk_merson << EOD
0.824849 0.295178 0.0001
0.819944 0.0255632 1e-05
0.799192 0.00269974 1e-06
0.935746 0.000514618 1e-07
0.847306 7.06355e-05 1e-08
EOD
$d_flagship_rk3 << EOD
0.856445 0.0418498 0.0001
0.841784 0.00519233 1e-05
0.851604 0.00109112 1e-06
0.865402 0.000766779 1e-07
1.07316 0.000184949 1e-08
EOD
$d_flagship_rk_feldberg << EOD
1.39412 0.433461 0.0001
1.33766 0.0320548 1e-05
1.35914 0.00228314 1e-06
1.29463 0.000248834 1e-07
1.31586 5.67485e-05 1e-08
EOD
$d_flagship_cpodes << EOD
1.46753 0.234068 0.0001
1.55321 0.0198307 1e-05
1.51111 0.00206706 1e-06
1.57759 0.000211742 1e-07
1.52057 5.64795e-05 1e-08
EOD
$d_flagship_generalized_alpha << EOD
0.0819099 0.0421636 0.0001
0.0813607 0.0418366 1e-05
0.142775 0.0354785 1e-06
0.278707 0.0203366 1e-07
0.616611 0.0116339 1e-08
EOD
$d_spinup_auto << EOD
0.097607 0.0328751 0.0001
0.467711 0.00281947 1e-05
0.4618 0.000197187 1e-06
0.348727 9.91927e-06 1e-07
0.355681 4.34361e-06 1e-08
EOD
$d_spinup_rk_merson << EOD
0.389054 0.00737839 0.0001
0.532739 0.00380245 1e-05
0.420627 0.000220361 1e-06
0.372755 6.22415e-06 1e-07
0.33895 3.40283e-06 1e-08
EOD
$d_spinup_rk3 << EOD
0.371244 0.000319618 0.0001
0.368338 0.000131235 1e-05
0.372515 0.000127715 1e-06
0.351923 8.4349e-05 1e-07
0.588723 9.49586e-06 1e-08
EOD
$d_spinup_rk_feldberg << EOD
1.00844 0.421671 0.0001
0.770765 0.0212186 1e-05
0.729165 0.00178053 1e-06
1.03673 0.000460459 1e-07
1.00621 4.28276e-05 1e-08
EOD
$d_spinup_cpodes << EOD
1.43177 1.11246 0.0001
0.551652 0.00409366 1e-05
0.543537 0.000406852 1e-06
0.634427 3.22947e-05 1e-07
0.648817 1.94026e-06 1e-08
EOD
$d_spinup_verlet << EOD
0.455265 0.0210987 0.0001
0.447792 0.00266462 1e-05
0.442359 0.00140091 1e-06
0.371226 0.00163988 1e-07
0.514525 0.000260734 1e-08
EOD
$d_spinup_generalized_alpha << EOD
0.0606871 0.47702 0.0001
0.0658367 0.147004 1e-05
0.0868693 0.0350497 1e-06
0.123086 0.00813895 1e-07
0.217975 0.00185033 1e-08
EOD
$d_swing_auto << EOD
0.158352 0.0911448 0.0001
0.532798 0.0331564 1e-05
0.759746 0.00492573 1e-06
1.07695 0.000886644 1e-07
1.72663 0.000124252 1e-08
EOD
$d_swing_rk_merson << EOD
0.158762 0.086141 0.0001
0.52587 0.0314303 1e-05
0.767282 0.00462776 1e-06
1.06319 0.000856978 1e-07
1.69101 0.00012008 1e-08
EOD
$d_swing_rk3 << EOD
0.410689 0.0596095 0.0001
1.36245 0.00936197 1e-05
2.87667 0.00103221 1e-06
5.78592 0.000117163 1e-07
12.0462 1.35395e-05 1e-08
EOD
$d_swing_rk_feldberg << EOD
0.538774 0.23914 0.0001
0.672117 0.03297 1e-05
0.878877 0.00552318 1e-06
1.28826 0.000900658 1e-07
2.03271 0.000134513 1e-08
EOD
$d_swing_cpodes << EOD
0.337574 0.0617339 0.0001
0.497775 0.0217027 1e-05
0.683869 0.00420293 1e-06
0.948092 0.000761982 1e-07
1.44407 0.000110612 1e-08
EOD
$d_swing_verlet << EOD
0.262373 0.160854 0.0001
0.405362 0.122076 1e-05
0.871159 0.0672952 1e-06
2.08594 0.0203284 1e-07
4.45361 0.00326129 1e-08
EOD
$d_swing_generalized_alpha << EOD
0.122004 0.538416 0.0001
0.361695 0.145573 1e-05
0.633013 0.0937728 1e-06
1.20929 0.0939415 1e-07
2.42539 0.0287139 1e-08
EOD
$d_fold_auto << EOD
0.126585 0.0862011 0.0001
0.419344 0.0294508 1e-05
0.625713 0.0042225 1e-06
0.912481 0.000719226 1e-07
1.43278 0.000105592 1e-08
EOD
$d_fold_rk_merson << EOD
0.135036 0.0791902 0.0001
0.41094 0.0276481 1e-05
0.620917 0.00391558 1e-06
0.897274 0.000691719 1e-07
1.41697 0.000100706 1e-08
EOD
$d_fold_rk3 << EOD
0.371933 0.0540325 0.0001
1.12492 0.00818362 1e-05
2.44465 0.00087653 1e-06
4.90606 9.93943e-05 1e-07
10.1361 1.17059e-05 1e-08
EOD
$d_fold_rk_feldberg << EOD
0.42929 0.204235 0.0001
0.550182 0.0263687 1e-05
0.720737 0.00442843 1e-06
1.09046 0.000668494 1e-07
1.68908 0.000105951 1e-08
EOD
$d_fold_cpodes << EOD
0.302103 0.0715765 0.0001
0.427722 0.0189872 1e-05
0.580812 0.00354089 1e-06
0.813732 0.000630237 1e-07
1.19763 9.60977e-05 1e-08
EOD
$d_fold_verlet << EOD
0.228164 0.152552 0.0001
0.341899 0.107014 1e-05
0.750285 0.0667667 1e-06
1.70069 0.0180544 1e-07
3.54512 0.00281141 1e-08
EOD
$d_fold_generalized_alpha << EOD
0.0972865 0.348897 0.0001
0.248011 0.131803 1e-05
0.419802 0.0970897 1e-06
0.777145 0.0817215 1e-07
1.53751 0.0224368 1e-08
EOD
$d_lift_auto << EOD
0.0292618 0.0486438 0.0001
0.0408463 0.0110143 1e-05
0.0575959 0.00168466 1e-06
0.0782573 0.000321862 1e-07
0.113544 5.02674e-05 1e-08
EOD
$d_lift_rk_merson << EOD
0.0441168 0.0390196 0.0001
0.0395509 0.010419 1e-05
0.0557716 0.00160084 1e-06
0.0724938 0.000319256 1e-07
0.109444 4.99303e-05 1e-08
EOD
$d_lift_rk3 << EOD
0.0360572 0.0315318 0.0001
0.0761347 0.00412499 1e-05
0.148884 0.000474193 1e-06
0.281074 5.37716e-05 1e-07
0.580426 5.85943e-06 1e-08
EOD
$d_lift_rk_feldberg << EOD
0.0372508 0.0997834 0.0001
0.0463502 0.0137822 1e-05
0.0673458 0.00190838 1e-06
0.0859366 0.00031114 1e-07
0.125313 5.44813e-05 1e-08
EOD
$d_lift_cpodes << EOD
0.0418697 0.0564431 0.0001
0.0414615 0.00676043 1e-05
0.0509836 0.00118687 1e-06
0.0665448 0.000238628 1e-07
0.0944259 3.84817e-05 1e-08
EOD
$d_lift_verlet << EOD
0.0389562 0.0962385 0.0001
0.0371236 0.0828836 1e-05
0.0661853 0.0224807 1e-06
0.12302 0.00476679 1e-07
0.25075 0.000958731 1e-08
EOD
$d_lift_generalized_alpha << EOD
0.00914168 1.10029 0.0001
0.0173294 0.211314 1e-05
0.0330155 0.0735732 1e-06
0.0644308 0.0196291 1e-07
0.137406 0.00431525 1e-08
EOD
$d_spinning_auto << EOD
0.108388 0.1185 0.0001
0.149893 0.0195125 1e-05
0.212724 0.0030462 1e-06
0.33035 0.000455395 1e-07
0.489585 7.06368e-05 1e-08
EOD
$d_spinning_rk_merson << EOD
0.105659 0.101868 0.0001
0.140027 0.0171042 1e-05
0.206713 0.00275241 1e-06
0.326364 0.000418752 1e-07
0.483161 6.4414e-05 1e-08
EOD
$d_spinning_rk3 << EOD
0.190512 0.0643155 0.0001
0.375331 0.00687736 1e-05
0.772278 0.000717264 1e-06
1.57037 7.50247e-05 1e-07
3.3321 7.86263e-06 1e-08
EOD
$d_spinning_rk_feldberg << EOD
0.136549 0.125354 0.0001
0.17663 0.0211295 1e-05
0.240807 0.00343132 1e-06
0.348657 0.000548598 1e-07
0.525771 9.12058e-05 1e-08
EOD
$d_spinning_cpodes << EOD
7.00964 1.02859 0.0001
16.2974 0.0107805 1e-05
21.6656 0.00156181 1e-06
EOD
$d_spinning_verlet << EOD
0.148393 1.88088 0.0001
0.186014 0.489265 1e-05
0.311566 0.10265 1e-06
0.614651 0.0202362 1e-07
1.25826 0.00407145 1e-08
EOD
$d_spinning_generalized_alpha << EOD
0.0644173 5.39271 0.0001
0.108409 1.74702 1e-05
0.190148 0.4508 1e-06
0.26498 0.10478 1e-07
0.526081 0.0231429 1e-08
EOD
$d_pendulum_auto << EOD
0.312164 0.826097 0.0001
0.481071 0.0729605 1e-05
0.773504 0.00837048 1e-06
1.20533 0.00113432 1e-07
2.0222 0.000139256 1e-08
EOD
$d_pendulum_rk_merson << EOD
0.310808 0.34636 0.0001
0.46935 0.0315653 1e-05
0.748472 0.00338118 1e-06
1.19008 0.000389845 1e-07
2.01561 7.08324e-05 1e-08
EOD
$d_pendulum_rk3 << EOD
0.700338 0.177384 0.0001
1.37229 0.0342112 1e-05
2.84606 0.00568018 1e-06
6.11812 0.000586788 1e-07
12.8562 5.62742e-05 1e-08
EOD
$d_pendulum_rk_feldberg << EOD
0.528804 0.226233 0.0001
0.761522 0.0370566 1e-05
0.99252 0.00277734 1e-06
1.02399 0.00140322 1e-07
1.5452 0.000312076 1e-08
EOD
$d_pendulum_cpodes << EOD
20.0226 11.1884 0.0001
6.98858 3.35183 1e-05
EOD
$d_pendulum_verlet << EOD
1.90473 25.1428 0.0001
0.632407 4.1561 1e-05
1.12266 3.54354 1e-06
2.31221 0.837542 1e-07
4.80234 0.197779 1e-08
EOD
$d_pendulum_generalized_alpha << EOD
0.294961 18.7134 0.0001
0.502597 4.53997 1e-05
0.913335 1.39567 1e-06
1.734 0.332212 1e-07
3.59695 0.0725053 1e-08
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
