<robot name="deep_chain">
  <link name="l0"/>
  <link name="l1"/>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l2"/>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l3"/>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l4"/>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l5"/>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l6"/>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l7"/>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l8"/>
  <joint name="j8" type="revolute"><parent link="l7"/><child link="l8"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l9"/>
  <joint name="j9" type="revolute"><parent link="l8"/><child link="l9"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l10"/>
  <joint name="j10" type="revolute"><parent link="l9"/><child link="l10"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l11"/>
  <joint name="j11" type="revolute"><parent link="l10"/><child link="l11"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l12"/>
  <joint name="j12" type="revolute"><parent link="l11"/><child link="l12"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l13"/>
  <joint name="j13" type="revolute"><parent link="l12"/><child link="l13"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l14"/>
  <joint name="j14" type="revolute"><parent link="l13"/><child link="l14"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l15"/>
  <joint name="j15" type="revolute"><parent link="l14"/><child link="l15"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l16"/>
  <joint name="j16" type="revolute"><parent link="l15"/><child link="l16"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l17"/>
  <joint name="j17" type="revolute"><parent link="l16"/><child link="l17"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l18"/>
  <joint name="j18" type="revolute"><parent link="l17"/><child link="l18"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l19"/>
  <joint name="j19" type="revolute"><parent link="l18"/><child link="l19"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l20"/>
  <joint name="j20" type="revolute"><parent link="l19"/><child link="l20"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l21"/>
  <joint name="j21" type="revolute"><parent link="l20"/><child link="l21"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l22"/>
  <joint name="j22" type="revolute"><parent link="l21"/><child link="l22"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l23"/>
  <joint name="j23" type="revolute"><parent link="l22"/><child link="l23"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l24"/>
  <joint name="j24" type="revolute"><parent link="l23"/><child link="l24"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l25"/>
  <joint name="j25" type="revolute"><parent link="l24"/><child link="l25"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l26"/>
  <joint name="j26" type="revolute"><parent link="l25"/><child link="l26"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l27"/>
  <joint name="j27" type="revolute"><parent link="l26"/><child link="l27"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l28"/>
  <joint name="j28" type="revolute"><parent link="l27"/><child link="l28"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l29"/>
  <joint name="j29" type="revolute"><parent link="l28"/><child link="l29"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l30"/>
  <joint name="j30" type="revolute"><parent link="l29"/><child link="l30"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l31"/>
  <joint name="j31" type="revolute"><parent link="l30"/><child link="l31"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l32"/>
  <joint name="j32" type="revolute"><parent link="l31"/><child link="l32"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l33"/>
  <joint name="j33" type="revolute"><parent link="l32"/><child link="l33"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l34"/>
  <joint name="j34" type="revolute"><parent link="l33"/><child link="l34"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l35"/>
  <joint name="j35" type="revolute"><parent link="l34"/><child link="l35"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l36"/>
  <joint name="j36" type="revolute"><parent link="l35"/><child link="l36"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l37"/>
  <joint name="j37" type="revolute"><parent link="l36"/><child link="l37"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l38"/>
  <joint name="j38" type="revolute"><parent link="l37"/><child link="l38"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l39"/>
  <joint name="j39" type="revolute"><parent link="l38"/><child link="l39"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l40"/>
  <joint name="j40" type="revolute"><parent link="l39"/><child link="l40"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l41"/>
  <joint name="j41" type="revolute"><parent link="l40"/><child link="l41"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l42"/>
  <joint name="j42" type="revolute"><parent link="l41"/><child link="l42"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l43"/>
  <joint name="j43" type="revolute"><parent link="l42"/><child link="l43"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l44"/>
  <joint name="j44" type="revolute"><parent link="l43"/><child link="l44"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l45"/>
  <joint name="j45" type="revolute"><parent link="l44"/><child link="l45"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l46"/>
  <joint name="j46" type="revolute"><parent link="l45"/><child link="l46"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l47"/>
  <joint name="j47" type="revolute"><parent link="l46"/><child link="l47"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l48"/>
  <joint name="j48" type="revolute"><parent link="l47"/><child link="l48"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l49"/>
  <joint name="j49" type="revolute"><parent link="l48"/><child link="l49"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l50"/>
  <joint name="j50" type="revolute"><parent link="l49"/><child link="l50"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l51"/>
  <joint name="j51" type="revolute"><parent link="l50"/><child link="l51"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l52"/>
  <joint name="j52" type="revolute"><parent link="l51"/><child link="l52"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l53"/>
  <joint name="j53" type="revolute"><parent link="l52"/><child link="l53"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l54"/>
  <joint name="j54" type="revolute"><parent link="l53"/><child link="l54"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l55"/>
  <joint name="j55" type="revolute"><parent link="l54"/><child link="l55"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l56"/>
  <joint name="j56" type="revolute"><parent link="l55"/><child link="l56"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l57"/>
  <joint name="j57" type="revolute"><parent link="l56"/><child link="l57"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l58"/>
  <joint name="j58" type="revolute"><parent link="l57"/><child link="l58"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l59"/>
  <joint name="j59" type="revolute"><parent link="l58"/><child link="l59"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l60"/>
  <joint name="j60" type="revolute"><parent link="l59"/><child link="l60"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l61"/>
  <joint name="j61" type="revolute"><parent link="l60"/><child link="l61"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l62"/>
  <joint name="j62" type="revolute"><parent link="l61"/><child link="l62"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l63"/>
  <joint name="j63" type="revolute"><parent link="l62"/><child link="l63"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l64"/>
  <joint name="j64" type="revolute"><parent link="l63"/><child link="l64"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l65"/>
  <joint name="j65" type="revolute"><parent link="l64"/><child link="l65"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l66"/>
  <joint name="j66" type="revolute"><parent link="l65"/><child link="l66"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l67"/>
  <joint name="j67" type="revolute"><parent link="l66"/><child link="l67"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l68"/>
  <joint name="j68" type="revolute"><parent link="l67"/><child link="l68"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l69"/>
  <joint name="j69" type="revolute"><parent link="l68"/><child link="l69"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l70"/>
  <joint name="j70" type="revolute"><parent link="l69"/><child link="l70"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l71"/>
  <joint name="j71" type="revolute"><parent link="l70"/><child link="l71"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l72"/>
  <joint name="j72" type="revolute"><parent link="l71"/><child link="l72"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l73"/>
  <joint name="j73" type="revolute"><parent link="l72"/><child link="l73"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l74"/>
  <joint name="j74" type="revolute"><parent link="l73"/><child link="l74"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l75"/>
  <joint name="j75" type="revolute"><parent link="l74"/><child link="l75"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l76"/>
  <joint name="j76" type="revolute"><parent link="l75"/><child link="l76"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l77"/>
  <joint name="j77" type="revolute"><parent link="l76"/><child link="l77"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l78"/>
  <joint name="j78" type="revolute"><parent link="l77"/><child link="l78"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l79"/>
  <joint name="j79" type="revolute"><parent link="l78"/><child link="l79"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l80"/>
  <joint name="j80" type="revolute"><parent link="l79"/><child link="l80"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l81"/>
  <joint name="j81" type="revolute"><parent link="l80"/><child link="l81"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l82"/>
  <joint name="j82" type="revolute"><parent link="l81"/><child link="l82"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l83"/>
  <joint name="j83" type="revolute"><parent link="l82"/><child link="l83"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l84"/>
  <joint name="j84" type="revolute"><parent link="l83"/><child link="l84"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l85"/>
  <joint name="j85" type="revolute"><parent link="l84"/><child link="l85"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l86"/>
  <joint name="j86" type="revolute"><parent link="l85"/><child link="l86"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l87"/>
  <joint name="j87" type="revolute"><parent link="l86"/><child link="l87"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l88"/>
  <joint name="j88" type="revolute"><parent link="l87"/><child link="l88"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l89"/>
  <joint name="j89" type="revolute"><parent link="l88"/><child link="l89"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l90"/>
  <joint name="j90" type="revolute"><parent link="l89"/><child link="l90"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l91"/>
  <joint name="j91" type="revolute"><parent link="l90"/><child link="l91"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l92"/>
  <joint name="j92" type="revolute"><parent link="l91"/><child link="l92"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l93"/>
  <joint name="j93" type="revolute"><parent link="l92"/><child link="l93"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l94"/>
  <joint name="j94" type="revolute"><parent link="l93"/><child link="l94"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l95"/>
  <joint name="j95" type="revolute"><parent link="l94"/><child link="l95"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l96"/>
  <joint name="j96" type="revolute"><parent link="l95"/><child link="l96"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l97"/>
  <joint name="j97" type="revolute"><parent link="l96"/><child link="l97"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l98"/>
  <joint name="j98" type="revolute"><parent link="l97"/><child link="l98"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l99"/>
  <joint name="j99" type="revolute"><parent link="l98"/><child link="l99"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l100"/>
  <joint name="j100" type="revolute"><parent link="l99"/><child link="l100"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l101"/>
  <joint name="j101" type="revolute"><parent link="l100"/><child link="l101"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l102"/>
  <joint name="j102" type="revolute"><parent link="l101"/><child link="l102"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l103"/>
  <joint name="j103" type="revolute"><parent link="l102"/><child link="l103"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l104"/>
  <joint name="j104" type="revolute"><parent link="l103"/><child link="l104"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l105"/>
  <joint name="j105" type="revolute"><parent link="l104"/><child link="l105"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l106"/>
  <joint name="j106" type="revolute"><parent link="l105"/><child link="l106"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l107"/>
  <joint name="j107" type="revolute"><parent link="l106"/><child link="l107"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l108"/>
  <joint name="j108" type="revolute"><parent link="l107"/><child link="l108"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l109"/>
  <joint name="j109" type="revolute"><parent link="l108"/><child link="l109"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l110"/>
  <joint name="j110" type="revolute"><parent link="l109"/><child link="l110"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l111"/>
  <joint name="j111" type="revolute"><parent link="l110"/><child link="l111"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l112"/>
  <joint name="j112" type="revolute"><parent link="l111"/><child link="l112"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l113"/>
  <joint name="j113" type="revolute"><parent link="l112"/><child link="l113"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l114"/>
  <joint name="j114" type="revolute"><parent link="l113"/><child link="l114"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l115"/>
  <joint name="j115" type="revolute"><parent link="l114"/><child link="l115"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l116"/>
  <joint name="j116" type="revolute"><parent link="l115"/><child link="l116"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l117"/>
  <joint name="j117" type="revolute"><parent link="l116"/><child link="l117"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l118"/>
  <joint name="j118" type="revolute"><parent link="l117"/><child link="l118"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l119"/>
  <joint name="j119" type="revolute"><parent link="l118"/><child link="l119"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l120"/>
  <joint name="j120" type="revolute"><parent link="l119"/><child link="l120"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l121"/>
  <joint name="j121" type="revolute"><parent link="l120"/><child link="l121"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l122"/>
  <joint name="j122" type="revolute"><parent link="l121"/><child link="l122"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l123"/>
  <joint name="j123" type="revolute"><parent link="l122"/><child link="l123"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l124"/>
  <joint name="j124" type="revolute"><parent link="l123"/><child link="l124"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l125"/>
  <joint name="j125" type="revolute"><parent link="l124"/><child link="l125"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l126"/>
  <joint name="j126" type="revolute"><parent link="l125"/><child link="l126"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l127"/>
  <joint name="j127" type="revolute"><parent link="l126"/><child link="l127"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l128"/>
  <joint name="j128" type="revolute"><parent link="l127"/><child link="l128"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l129"/>
  <joint name="j129" type="revolute"><parent link="l128"/><child link="l129"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l130"/>
  <joint name="j130" type="revolute"><parent link="l129"/><child link="l130"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l131"/>
  <joint name="j131" type="revolute"><parent link="l130"/><child link="l131"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l132"/>
  <joint name="j132" type="revolute"><parent link="l131"/><child link="l132"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l133"/>
  <joint name="j133" type="revolute"><parent link="l132"/><child link="l133"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l134"/>
  <joint name="j134" type="revolute"><parent link="l133"/><child link="l134"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l135"/>
  <joint name="j135" type="revolute"><parent link="l134"/><child link="l135"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l136"/>
  <joint name="j136" type="revolute"><parent link="l135"/><child link="l136"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l137"/>
  <joint name="j137" type="revolute"><parent link="l136"/><child link="l137"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l138"/>
  <joint name="j138" type="revolute"><parent link="l137"/><child link="l138"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l139"/>
  <joint name="j139" type="revolute"><parent link="l138"/><child link="l139"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l140"/>
  <joint name="j140" type="revolute"><parent link="l139"/><child link="l140"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l141"/>
  <joint name="j141" type="revolute"><parent link="l140"/><child link="l141"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l142"/>
  <joint name="j142" type="revolute"><parent link="l141"/><child link="l142"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l143"/>
  <joint name="j143" type="revolute"><parent link="l142"/><child link="l143"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l144"/>
  <joint name="j144" type="revolute"><parent link="l143"/><child link="l144"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l145"/>
  <joint name="j145" type="revolute"><parent link="l144"/><child link="l145"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l146"/>
  <joint name="j146" type="revolute"><parent link="l145"/><child link="l146"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l147"/>
  <joint name="j147" type="revolute"><parent link="l146"/><child link="l147"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l148"/>
  <joint name="j148" type="revolute"><parent link="l147"/><child link="l148"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l149"/>
  <joint name="j149" type="revolute"><parent link="l148"/><child link="l149"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l150"/>
  <joint name="j150" type="revolute"><parent link="l149"/><child link="l150"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l151"/>
  <joint name="j151" type="revolute"><parent link="l150"/><child link="l151"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l152"/>
  <joint name="j152" type="revolute"><parent link="l151"/><child link="l152"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l153"/>
  <joint name="j153" type="revolute"><parent link="l152"/><child link="l153"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l154"/>
  <joint name="j154" type="revolute"><parent link="l153"/><child link="l154"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l155"/>
  <joint name="j155" type="revolute"><parent link="l154"/><child link="l155"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l156"/>
  <joint name="j156" type="revolute"><parent link="l155"/><child link="l156"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l157"/>
  <joint name="j157" type="revolute"><parent link="l156"/><child link="l157"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l158"/>
  <joint name="j158" type="revolute"><parent link="l157"/><child link="l158"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l159"/>
  <joint name="j159" type="revolute"><parent link="l158"/><child link="l159"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l160"/>
  <joint name="j160" type="revolute"><parent link="l159"/><child link="l160"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l161"/>
  <joint name="j161" type="revolute"><parent link="l160"/><child link="l161"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l162"/>
  <joint name="j162" type="revolute"><parent link="l161"/><child link="l162"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l163"/>
  <joint name="j163" type="revolute"><parent link="l162"/><child link="l163"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l164"/>
  <joint name="j164" type="revolute"><parent link="l163"/><child link="l164"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l165"/>
  <joint name="j165" type="revolute"><parent link="l164"/><child link="l165"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l166"/>
  <joint name="j166" type="revolute"><parent link="l165"/><child link="l166"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l167"/>
  <joint name="j167" type="revolute"><parent link="l166"/><child link="l167"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l168"/>
  <joint name="j168" type="revolute"><parent link="l167"/><child link="l168"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l169"/>
  <joint name="j169" type="revolute"><parent link="l168"/><child link="l169"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l170"/>
  <joint name="j170" type="revolute"><parent link="l169"/><child link="l170"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l171"/>
  <joint name="j171" type="revolute"><parent link="l170"/><child link="l171"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l172"/>
  <joint name="j172" type="revolute"><parent link="l171"/><child link="l172"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l173"/>
  <joint name="j173" type="revolute"><parent link="l172"/><child link="l173"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l174"/>
  <joint name="j174" type="revolute"><parent link="l173"/><child link="l174"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l175"/>
  <joint name="j175" type="revolute"><parent link="l174"/><child link="l175"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l176"/>
  <joint name="j176" type="revolute"><parent link="l175"/><child link="l176"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l177"/>
  <joint name="j177" type="revolute"><parent link="l176"/><child link="l177"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l178"/>
  <joint name="j178" type="revolute"><parent link="l177"/><child link="l178"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l179"/>
  <joint name="j179" type="revolute"><parent link="l178"/><child link="l179"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l180"/>
  <joint name="j180" type="revolute"><parent link="l179"/><child link="l180"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l181"/>
  <joint name="j181" type="revolute"><parent link="l180"/><child link="l181"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l182"/>
  <joint name="j182" type="revolute"><parent link="l181"/><child link="l182"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l183"/>
  <joint name="j183" type="revolute"><parent link="l182"/><child link="l183"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l184"/>
  <joint name="j184" type="revolute"><parent link="l183"/><child link="l184"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l185"/>
  <joint name="j185" type="revolute"><parent link="l184"/><child link="l185"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l186"/>
  <joint name="j186" type="revolute"><parent link="l185"/><child link="l186"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l187"/>
  <joint name="j187" type="revolute"><parent link="l186"/><child link="l187"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l188"/>
  <joint name="j188" type="revolute"><parent link="l187"/><child link="l188"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l189"/>
  <joint name="j189" type="revolute"><parent link="l188"/><child link="l189"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l190"/>
  <joint name="j190" type="revolute"><parent link="l189"/><child link="l190"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l191"/>
  <joint name="j191" type="revolute"><parent link="l190"/><child link="l191"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l192"/>
  <joint name="j192" type="revolute"><parent link="l191"/><child link="l192"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l193"/>
  <joint name="j193" type="revolute"><parent link="l192"/><child link="l193"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l194"/>
  <joint name="j194" type="revolute"><parent link="l193"/><child link="l194"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l195"/>
  <joint name="j195" type="revolute"><parent link="l194"/><child link="l195"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l196"/>
  <joint name="j196" type="revolute"><parent link="l195"/><child link="l196"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l197"/>
  <joint name="j197" type="revolute"><parent link="l196"/><child link="l197"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l198"/>
  <joint name="j198" type="revolute"><parent link="l197"/><child link="l198"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l199"/>
  <joint name="j199" type="revolute"><parent link="l198"/><child link="l199"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l200"/>
  <joint name="j200" type="revolute"><parent link="l199"/><child link="l200"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l201"/>
  <joint name="j201" type="revolute"><parent link="l200"/><child link="l201"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l202"/>
  <joint name="j202" type="revolute"><parent link="l201"/><child link="l202"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l203"/>
  <joint name="j203" type="revolute"><parent link="l202"/><child link="l203"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l204"/>
  <joint name="j204" type="revolute"><parent link="l203"/><child link="l204"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l205"/>
  <joint name="j205" type="revolute"><parent link="l204"/><child link="l205"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l206"/>
  <joint name="j206" type="revolute"><parent link="l205"/><child link="l206"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l207"/>
  <joint name="j207" type="revolute"><parent link="l206"/><child link="l207"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l208"/>
  <joint name="j208" type="revolute"><parent link="l207"/><child link="l208"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l209"/>
  <joint name="j209" type="revolute"><parent link="l208"/><child link="l209"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l210"/>
  <joint name="j210" type="revolute"><parent link="l209"/><child link="l210"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l211"/>
  <joint name="j211" type="revolute"><parent link="l210"/><child link="l211"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l212"/>
  <joint name="j212" type="revolute"><parent link="l211"/><child link="l212"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l213"/>
  <joint name="j213" type="revolute"><parent link="l212"/><child link="l213"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l214"/>
  <joint name="j214" type="revolute"><parent link="l213"/><child link="l214"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l215"/>
  <joint name="j215" type="revolute"><parent link="l214"/><child link="l215"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l216"/>
  <joint name="j216" type="revolute"><parent link="l215"/><child link="l216"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l217"/>
  <joint name="j217" type="revolute"><parent link="l216"/><child link="l217"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l218"/>
  <joint name="j218" type="revolute"><parent link="l217"/><child link="l218"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l219"/>
  <joint name="j219" type="revolute"><parent link="l218"/><child link="l219"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l220"/>
  <joint name="j220" type="revolute"><parent link="l219"/><child link="l220"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l221"/>
  <joint name="j221" type="revolute"><parent link="l220"/><child link="l221"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l222"/>
  <joint name="j222" type="revolute"><parent link="l221"/><child link="l222"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l223"/>
  <joint name="j223" type="revolute"><parent link="l222"/><child link="l223"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l224"/>
  <joint name="j224" type="revolute"><parent link="l223"/><child link="l224"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l225"/>
  <joint name="j225" type="revolute"><parent link="l224"/><child link="l225"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l226"/>
  <joint name="j226" type="revolute"><parent link="l225"/><child link="l226"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l227"/>
  <joint name="j227" type="revolute"><parent link="l226"/><child link="l227"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l228"/>
  <joint name="j228" type="revolute"><parent link="l227"/><child link="l228"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l229"/>
  <joint name="j229" type="revolute"><parent link="l228"/><child link="l229"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l230"/>
  <joint name="j230" type="revolute"><parent link="l229"/><child link="l230"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l231"/>
  <joint name="j231" type="revolute"><parent link="l230"/><child link="l231"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l232"/>
  <joint name="j232" type="revolute"><parent link="l231"/><child link="l232"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l233"/>
  <joint name="j233" type="revolute"><parent link="l232"/><child link="l233"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l234"/>
  <joint name="j234" type="revolute"><parent link="l233"/><child link="l234"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l235"/>
  <joint name="j235" type="revolute"><parent link="l234"/><child link="l235"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l236"/>
  <joint name="j236" type="revolute"><parent link="l235"/><child link="l236"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l237"/>
  <joint name="j237" type="revolute"><parent link="l236"/><child link="l237"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l238"/>
  <joint name="j238" type="revolute"><parent link="l237"/><child link="l238"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l239"/>
  <joint name="j239" type="revolute"><parent link="l238"/><child link="l239"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l240"/>
  <joint name="j240" type="revolute"><parent link="l239"/><child link="l240"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l241"/>
  <joint name="j241" type="revolute"><parent link="l240"/><child link="l241"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l242"/>
  <joint name="j242" type="revolute"><parent link="l241"/><child link="l242"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l243"/>
  <joint name="j243" type="revolute"><parent link="l242"/><child link="l243"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l244"/>
  <joint name="j244" type="revolute"><parent link="l243"/><child link="l244"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l245"/>
  <joint name="j245" type="revolute"><parent link="l244"/><child link="l245"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l246"/>
  <joint name="j246" type="revolute"><parent link="l245"/><child link="l246"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l247"/>
  <joint name="j247" type="revolute"><parent link="l246"/><child link="l247"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l248"/>
  <joint name="j248" type="revolute"><parent link="l247"/><child link="l248"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l249"/>
  <joint name="j249" type="revolute"><parent link="l248"/><child link="l249"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l250"/>
  <joint name="j250" type="revolute"><parent link="l249"/><child link="l250"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l251"/>
  <joint name="j251" type="revolute"><parent link="l250"/><child link="l251"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l252"/>
  <joint name="j252" type="revolute"><parent link="l251"/><child link="l252"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l253"/>
  <joint name="j253" type="revolute"><parent link="l252"/><child link="l253"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l254"/>
  <joint name="j254" type="revolute"><parent link="l253"/><child link="l254"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l255"/>
  <joint name="j255" type="revolute"><parent link="l254"/><child link="l255"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l256"/>
  <joint name="j256" type="revolute"><parent link="l255"/><child link="l256"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l257"/>
  <joint name="j257" type="revolute"><parent link="l256"/><child link="l257"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l258"/>
  <joint name="j258" type="revolute"><parent link="l257"/><child link="l258"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l259"/>
  <joint name="j259" type="revolute"><parent link="l258"/><child link="l259"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l260"/>
  <joint name="j260" type="revolute"><parent link="l259"/><child link="l260"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l261"/>
  <joint name="j261" type="revolute"><parent link="l260"/><child link="l261"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l262"/>
  <joint name="j262" type="revolute"><parent link="l261"/><child link="l262"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l263"/>
  <joint name="j263" type="revolute"><parent link="l262"/><child link="l263"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l264"/>
  <joint name="j264" type="revolute"><parent link="l263"/><child link="l264"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l265"/>
  <joint name="j265" type="revolute"><parent link="l264"/><child link="l265"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l266"/>
  <joint name="j266" type="revolute"><parent link="l265"/><child link="l266"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l267"/>
  <joint name="j267" type="revolute"><parent link="l266"/><child link="l267"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l268"/>
  <joint name="j268" type="revolute"><parent link="l267"/><child link="l268"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l269"/>
  <joint name="j269" type="revolute"><parent link="l268"/><child link="l269"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l270"/>
  <joint name="j270" type="revolute"><parent link="l269"/><child link="l270"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l271"/>
  <joint name="j271" type="revolute"><parent link="l270"/><child link="l271"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l272"/>
  <joint name="j272" type="revolute"><parent link="l271"/><child link="l272"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l273"/>
  <joint name="j273" type="revolute"><parent link="l272"/><child link="l273"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l274"/>
  <joint name="j274" type="revolute"><parent link="l273"/><child link="l274"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l275"/>
  <joint name="j275" type="revolute"><parent link="l274"/><child link="l275"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l276"/>
  <joint name="j276" type="revolute"><parent link="l275"/><child link="l276"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l277"/>
  <joint name="j277" type="revolute"><parent link="l276"/><child link="l277"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l278"/>
  <joint name="j278" type="revolute"><parent link="l277"/><child link="l278"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l279"/>
  <joint name="j279" type="revolute"><parent link="l278"/><child link="l279"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l280"/>
  <joint name="j280" type="revolute"><parent link="l279"/><child link="l280"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l281"/>
  <joint name="j281" type="revolute"><parent link="l280"/><child link="l281"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l282"/>
  <joint name="j282" type="revolute"><parent link="l281"/><child link="l282"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l283"/>
  <joint name="j283" type="revolute"><parent link="l282"/><child link="l283"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l284"/>
  <joint name="j284" type="revolute"><parent link="l283"/><child link="l284"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l285"/>
  <joint name="j285" type="revolute"><parent link="l284"/><child link="l285"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l286"/>
  <joint name="j286" type="revolute"><parent link="l285"/><child link="l286"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l287"/>
  <joint name="j287" type="revolute"><parent link="l286"/><child link="l287"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l288"/>
  <joint name="j288" type="revolute"><parent link="l287"/><child link="l288"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l289"/>
  <joint name="j289" type="revolute"><parent link="l288"/><child link="l289"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l290"/>
  <joint name="j290" type="revolute"><parent link="l289"/><child link="l290"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l291"/>
  <joint name="j291" type="revolute"><parent link="l290"/><child link="l291"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l292"/>
  <joint name="j292" type="revolute"><parent link="l291"/><child link="l292"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l293"/>
  <joint name="j293" type="revolute"><parent link="l292"/><child link="l293"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l294"/>
  <joint name="j294" type="revolute"><parent link="l293"/><child link="l294"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l295"/>
  <joint name="j295" type="revolute"><parent link="l294"/><child link="l295"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l296"/>
  <joint name="j296" type="revolute"><parent link="l295"/><child link="l296"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l297"/>
  <joint name="j297" type="revolute"><parent link="l296"/><child link="l297"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l298"/>
  <joint name="j298" type="revolute"><parent link="l297"/><child link="l298"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l299"/>
  <joint name="j299" type="revolute"><parent link="l298"/><child link="l299"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l300"/>
  <joint name="j300" type="revolute"><parent link="l299"/><child link="l300"/><origin xyz="0 0 0.01" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
