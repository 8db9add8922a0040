<robot name="chain">
<link name="l0"/>
<link name="l1"/>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="l2"/>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>
<link name="l3"/>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j2"/></joint>
<link name="l4"/>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j3"/></joint>
<link name="l5"/>
<joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j4"/></joint>
<link name="l6"/>
<joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j5"/></joint>
<link name="l7"/>
<joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j6"/></joint>
<link name="l8"/>
<joint name="j8" type="revolute"><parent link="l7"/><child link="l8"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j7"/></joint>
<link name="l9"/>
<joint name="j9" type="revolute"><parent link="l8"/><child link="l9"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j8"/></joint>
<link name="l10"/>
<joint name="j10" type="revolute"><parent link="l9"/><child link="l10"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j9"/></joint>
<link name="l11"/>
<joint name="j11" type="revolute"><parent link="l10"/><child link="l11"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j10"/></joint>
<link name="l12"/>
<joint name="j12" type="revolute"><parent link="l11"/><child link="l12"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j11"/></joint>
<link name="l13"/>
<joint name="j13" type="revolute"><parent link="l12"/><child link="l13"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j12"/></joint>
<link name="l14"/>
<joint name="j14" type="revolute"><parent link="l13"/><child link="l14"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j13"/></joint>
<link name="l15"/>
<joint name="j15" type="revolute"><parent link="l14"/><child link="l15"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j14"/></joint>
<link name="l16"/>
<joint name="j16" type="revolute"><parent link="l15"/><child link="l16"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j15"/></joint>
<link name="l17"/>
<joint name="j17" type="revolute"><parent link="l16"/><child link="l17"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j16"/></joint>
<link name="l18"/>
<joint name="j18" type="revolute"><parent link="l17"/><child link="l18"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j17"/></joint>
<link name="l19"/>
<joint name="j19" type="revolute"><parent link="l18"/><child link="l19"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j18"/></joint>
<link name="l20"/>
<joint name="j20" type="revolute"><parent link="l19"/><child link="l20"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j19"/></joint>
<link name="l21"/>
<joint name="j21" type="revolute"><parent link="l20"/><child link="l21"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j20"/></joint>
<link name="l22"/>
<joint name="j22" type="revolute"><parent link="l21"/><child link="l22"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j21"/></joint>
<link name="l23"/>
<joint name="j23" type="revolute"><parent link="l22"/><child link="l23"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j22"/></joint>
<link name="l24"/>
<joint name="j24" type="revolute"><parent link="l23"/><child link="l24"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j23"/></joint>
<link name="l25"/>
<joint name="j25" type="revolute"><parent link="l24"/><child link="l25"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j24"/></joint>
<link name="l26"/>
<joint name="j26" type="revolute"><parent link="l25"/><child link="l26"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j25"/></joint>
<link name="l27"/>
<joint name="j27" type="revolute"><parent link="l26"/><child link="l27"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j26"/></joint>
<link name="l28"/>
<joint name="j28" type="revolute"><parent link="l27"/><child link="l28"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j27"/></joint>
<link name="l29"/>
<joint name="j29" type="revolute"><parent link="l28"/><child link="l29"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j28"/></joint>
<link name="l30"/>
<joint name="j30" type="revolute"><parent link="l29"/><child link="l30"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j29"/></joint>
<link name="l31"/>
<joint name="j31" type="revolute"><parent link="l30"/><child link="l31"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j30"/></joint>
<link name="l32"/>
<joint name="j32" type="revolute"><parent link="l31"/><child link="l32"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j31"/></joint>
<link name="l33"/>
<joint name="j33" type="revolute"><parent link="l32"/><child link="l33"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j32"/></joint>
<link name="l34"/>
<joint name="j34" type="revolute"><parent link="l33"/><child link="l34"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j33"/></joint>
<link name="l35"/>
<joint name="j35" type="revolute"><parent link="l34"/><child link="l35"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j34"/></joint>
<link name="l36"/>
<joint name="j36" type="revolute"><parent link="l35"/><child link="l36"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j35"/></joint>
<link name="l37"/>
<joint name="j37" type="revolute"><parent link="l36"/><child link="l37"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j36"/></joint>
<link name="l38"/>
<joint name="j38" type="revolute"><parent link="l37"/><child link="l38"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j37"/></joint>
<link name="l39"/>
<joint name="j39" type="revolute"><parent link="l38"/><child link="l39"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j38"/></joint>
<link name="l40"/>
<joint name="j40" type="revolute"><parent link="l39"/><child link="l40"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j39"/></joint>
<link name="l41"/>
<joint name="j41" type="revolute"><parent link="l40"/><child link="l41"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j40"/></joint>
<link name="l42"/>
<joint name="j42" type="revolute"><parent link="l41"/><child link="l42"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j41"/></joint>
<link name="l43"/>
<joint name="j43" type="revolute"><parent link="l42"/><child link="l43"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j42"/></joint>
<link name="l44"/>
<joint name="j44" type="revolute"><parent link="l43"/><child link="l44"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j43"/></joint>
<link name="l45"/>
<joint name="j45" type="revolute"><parent link="l44"/><child link="l45"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j44"/></joint>
<link name="l46"/>
<joint name="j46" type="revolute"><parent link="l45"/><child link="l46"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j45"/></joint>
<link name="l47"/>
<joint name="j47" type="revolute"><parent link="l46"/><child link="l47"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j46"/></joint>
<link name="l48"/>
<joint name="j48" type="revolute"><parent link="l47"/><child link="l48"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j47"/></joint>
<link name="l49"/>
<joint name="j49" type="revolute"><parent link="l48"/><child link="l49"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j48"/></joint>
<link name="l50"/>
<joint name="j50" type="revolute"><parent link="l49"/><child link="l50"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j49"/></joint>
<link name="l51"/>
<joint name="j51" type="revolute"><parent link="l50"/><child link="l51"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j50"/></joint>
<link name="l52"/>
<joint name="j52" type="revolute"><parent link="l51"/><child link="l52"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j51"/></joint>
<link name="l53"/>
<joint name="j53" type="revolute"><parent link="l52"/><child link="l53"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j52"/></joint>
<link name="l54"/>
<joint name="j54" type="revolute"><parent link="l53"/><child link="l54"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j53"/></joint>
<link name="l55"/>
<joint name="j55" type="revolute"><parent link="l54"/><child link="l55"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j54"/></joint>
<link name="l56"/>
<joint name="j56" type="revolute"><parent link="l55"/><child link="l56"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j55"/></joint>
<link name="l57"/>
<joint name="j57" type="revolute"><parent link="l56"/><child link="l57"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j56"/></joint>
<link name="l58"/>
<joint name="j58" type="revolute"><parent link="l57"/><child link="l58"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j57"/></joint>
<link name="l59"/>
<joint name="j59" type="revolute"><parent link="l58"/><child link="l59"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j58"/></joint>
<link name="l60"/>
<joint name="j60" type="revolute"><parent link="l59"/><child link="l60"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j59"/></joint>
<link name="l61"/>
<joint name="j61" type="revolute"><parent link="l60"/><child link="l61"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j60"/></joint>
<link name="l62"/>
<joint name="j62" type="revolute"><parent link="l61"/><child link="l62"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j61"/></joint>
<link name="l63"/>
<joint name="j63" type="revolute"><parent link="l62"/><child link="l63"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j62"/></joint>
<link name="l64"/>
<joint name="j64" type="revolute"><parent link="l63"/><child link="l64"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j63"/></joint>
<link name="l65"/>
<joint name="j65" type="revolute"><parent link="l64"/><child link="l65"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j64"/></joint>
<link name="l66"/>
<joint name="j66" type="revolute"><parent link="l65"/><child link="l66"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j65"/></joint>
<link name="l67"/>
<joint name="j67" type="revolute"><parent link="l66"/><child link="l67"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j66"/></joint>
<link name="l68"/>
<joint name="j68" type="revolute"><parent link="l67"/><child link="l68"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j67"/></joint>
<link name="l69"/>
<joint name="j69" type="revolute"><parent link="l68"/><child link="l69"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j68"/></joint>
<link name="l70"/>
<joint name="j70" type="revolute"><parent link="l69"/><child link="l70"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j69"/></joint>
<link name="l71"/>
<joint name="j71" type="revolute"><parent link="l70"/><child link="l71"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j70"/></joint>
<link name="l72"/>
<joint name="j72" type="revolute"><parent link="l71"/><child link="l72"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j71"/></joint>
<link name="l73"/>
<joint name="j73" type="revolute"><parent link="l72"/><child link="l73"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j72"/></joint>
<link name="l74"/>
<joint name="j74" type="revolute"><parent link="l73"/><child link="l74"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j73"/></joint>
<link name="l75"/>
<joint name="j75" type="revolute"><parent link="l74"/><child link="l75"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j74"/></joint>
<link name="l76"/>
<joint name="j76" type="revolute"><parent link="l75"/><child link="l76"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j75"/></joint>
<link name="l77"/>
<joint name="j77" type="revolute"><parent link="l76"/><child link="l77"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j76"/></joint>
<link name="l78"/>
<joint name="j78" type="revolute"><parent link="l77"/><child link="l78"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j77"/></joint>
<link name="l79"/>
<joint name="j79" type="revolute"><parent link="l78"/><child link="l79"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j78"/></joint>
<link name="l80"/>
<joint name="j80" type="revolute"><parent link="l79"/><child link="l80"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j79"/></joint>
<link name="l81"/>
<joint name="j81" type="revolute"><parent link="l80"/><child link="l81"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j80"/></joint>
<link name="l82"/>
<joint name="j82" type="revolute"><parent link="l81"/><child link="l82"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j81"/></joint>
<link name="l83"/>
<joint name="j83" type="revolute"><parent link="l82"/><child link="l83"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j82"/></joint>
<link name="l84"/>
<joint name="j84" type="revolute"><parent link="l83"/><child link="l84"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j83"/></joint>
<link name="l85"/>
<joint name="j85" type="revolute"><parent link="l84"/><child link="l85"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j84"/></joint>
<link name="l86"/>
<joint name="j86" type="revolute"><parent link="l85"/><child link="l86"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j85"/></joint>
<link name="l87"/>
<joint name="j87" type="revolute"><parent link="l86"/><child link="l87"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j86"/></joint>
<link name="l88"/>
<joint name="j88" type="revolute"><parent link="l87"/><child link="l88"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j87"/></joint>
<link name="l89"/>
<joint name="j89" type="revolute"><parent link="l88"/><child link="l89"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j88"/></joint>
<link name="l90"/>
<joint name="j90" type="revolute"><parent link="l89"/><child link="l90"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j89"/></joint>
<link name="l91"/>
<joint name="j91" type="revolute"><parent link="l90"/><child link="l91"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j90"/></joint>
<link name="l92"/>
<joint name="j92" type="revolute"><parent link="l91"/><child link="l92"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j91"/></joint>
<link name="l93"/>
<joint name="j93" type="revolute"><parent link="l92"/><child link="l93"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j92"/></joint>
<link name="l94"/>
<joint name="j94" type="revolute"><parent link="l93"/><child link="l94"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j93"/></joint>
<link name="l95"/>
<joint name="j95" type="revolute"><parent link="l94"/><child link="l95"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j94"/></joint>
<link name="l96"/>
<joint name="j96" type="revolute"><parent link="l95"/><child link="l96"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j95"/></joint>
<link name="l97"/>
<joint name="j97" type="revolute"><parent link="l96"/><child link="l97"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j96"/></joint>
<link name="l98"/>
<joint name="j98" type="revolute"><parent link="l97"/><child link="l98"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j97"/></joint>
<link name="l99"/>
<joint name="j99" type="revolute"><parent link="l98"/><child link="l99"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j98"/></joint>
<link name="l100"/>
<joint name="j100" type="revolute"><parent link="l99"/><child link="l100"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j99"/></joint>
<link name="l101"/>
<joint name="j101" type="revolute"><parent link="l100"/><child link="l101"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j100"/></joint>
<link name="l102"/>
<joint name="j102" type="revolute"><parent link="l101"/><child link="l102"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j101"/></joint>
<link name="l103"/>
<joint name="j103" type="revolute"><parent link="l102"/><child link="l103"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j102"/></joint>
<link name="l104"/>
<joint name="j104" type="revolute"><parent link="l103"/><child link="l104"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j103"/></joint>
<link name="l105"/>
<joint name="j105" type="revolute"><parent link="l104"/><child link="l105"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j104"/></joint>
<link name="l106"/>
<joint name="j106" type="revolute"><parent link="l105"/><child link="l106"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j105"/></joint>
<link name="l107"/>
<joint name="j107" type="revolute"><parent link="l106"/><child link="l107"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j106"/></joint>
<link name="l108"/>
<joint name="j108" type="revolute"><parent link="l107"/><child link="l108"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j107"/></joint>
<link name="l109"/>
<joint name="j109" type="revolute"><parent link="l108"/><child link="l109"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j108"/></joint>
<link name="l110"/>
<joint name="j110" type="revolute"><parent link="l109"/><child link="l110"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j109"/></joint>
<link name="l111"/>
<joint name="j111" type="revolute"><parent link="l110"/><child link="l111"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j110"/></joint>
<link name="l112"/>
<joint name="j112" type="revolute"><parent link="l111"/><child link="l112"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j111"/></joint>
<link name="l113"/>
<joint name="j113" type="revolute"><parent link="l112"/><child link="l113"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j112"/></joint>
<link name="l114"/>
<joint name="j114" type="revolute"><parent link="l113"/><child link="l114"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j113"/></joint>
<link name="l115"/>
<joint name="j115" type="revolute"><parent link="l114"/><child link="l115"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j114"/></joint>
<link name="l116"/>
<joint name="j116" type="revolute"><parent link="l115"/><child link="l116"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j115"/></joint>
<link name="l117"/>
<joint name="j117" type="revolute"><parent link="l116"/><child link="l117"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j116"/></joint>
<link name="l118"/>
<joint name="j118" type="revolute"><parent link="l117"/><child link="l118"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j117"/></joint>
<link name="l119"/>
<joint name="j119" type="revolute"><parent link="l118"/><child link="l119"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j118"/></joint>
<link name="l120"/>
<joint name="j120" type="revolute"><parent link="l119"/><child link="l120"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j119"/></joint>
<link name="l121"/>
<joint name="j121" type="revolute"><parent link="l120"/><child link="l121"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j120"/></joint>
<link name="l122"/>
<joint name="j122" type="revolute"><parent link="l121"/><child link="l122"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j121"/></joint>
<link name="l123"/>
<joint name="j123" type="revolute"><parent link="l122"/><child link="l123"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j122"/></joint>
<link name="l124"/>
<joint name="j124" type="revolute"><parent link="l123"/><child link="l124"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j123"/></joint>
<link name="l125"/>
<joint name="j125" type="revolute"><parent link="l124"/><child link="l125"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j124"/></joint>
<link name="l126"/>
<joint name="j126" type="revolute"><parent link="l125"/><child link="l126"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j125"/></joint>
<link name="l127"/>
<joint name="j127" type="revolute"><parent link="l126"/><child link="l127"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j126"/></joint>
<link name="l128"/>
<joint name="j128" type="revolute"><parent link="l127"/><child link="l128"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j127"/></joint>
<link name="l129"/>
<joint name="j129" type="revolute"><parent link="l128"/><child link="l129"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j128"/></joint>
<link name="l130"/>
<joint name="j130" type="revolute"><parent link="l129"/><child link="l130"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j129"/></joint>
<link name="l131"/>
<joint name="j131" type="revolute"><parent link="l130"/><child link="l131"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j130"/></joint>
<link name="l132"/>
<joint name="j132" type="revolute"><parent link="l131"/><child link="l132"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j131"/></joint>
<link name="l133"/>
<joint name="j133" type="revolute"><parent link="l132"/><child link="l133"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j132"/></joint>
<link name="l134"/>
<joint name="j134" type="revolute"><parent link="l133"/><child link="l134"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j133"/></joint>
<link name="l135"/>
<joint name="j135" type="revolute"><parent link="l134"/><child link="l135"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j134"/></joint>
<link name="l136"/>
<joint name="j136" type="revolute"><parent link="l135"/><child link="l136"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j135"/></joint>
<link name="l137"/>
<joint name="j137" type="revolute"><parent link="l136"/><child link="l137"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j136"/></joint>
<link name="l138"/>
<joint name="j138" type="revolute"><parent link="l137"/><child link="l138"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j137"/></joint>
<link name="l139"/>
<joint name="j139" type="revolute"><parent link="l138"/><child link="l139"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j138"/></joint>
<link name="l140"/>
<joint name="j140" type="revolute"><parent link="l139"/><child link="l140"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j139"/></joint>
<link name="l141"/>
<joint name="j141" type="revolute"><parent link="l140"/><child link="l141"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j140"/></joint>
<link name="l142"/>
<joint name="j142" type="revolute"><parent link="l141"/><child link="l142"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j141"/></joint>
<link name="l143"/>
<joint name="j143" type="revolute"><parent link="l142"/><child link="l143"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j142"/></joint>
<link name="l144"/>
<joint name="j144" type="revolute"><parent link="l143"/><child link="l144"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j143"/></joint>
<link name="l145"/>
<joint name="j145" type="revolute"><parent link="l144"/><child link="l145"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j144"/></joint>
<link name="l146"/>
<joint name="j146" type="revolute"><parent link="l145"/><child link="l146"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j145"/></joint>
<link name="l147"/>
<joint name="j147" type="revolute"><parent link="l146"/><child link="l147"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j146"/></joint>
<link name="l148"/>
<joint name="j148" type="revolute"><parent link="l147"/><child link="l148"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j147"/></joint>
<link name="l149"/>
<joint name="j149" type="revolute"><parent link="l148"/><child link="l149"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j148"/></joint>
<link name="l150"/>
<joint name="j150" type="revolute"><parent link="l149"/><child link="l150"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j149"/></joint>
<link name="l151"/>
<joint name="j151" type="revolute"><parent link="l150"/><child link="l151"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j150"/></joint>
<link name="l152"/>
<joint name="j152" type="revolute"><parent link="l151"/><child link="l152"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j151"/></joint>
<link name="l153"/>
<joint name="j153" type="revolute"><parent link="l152"/><child link="l153"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j152"/></joint>
<link name="l154"/>
<joint name="j154" type="revolute"><parent link="l153"/><child link="l154"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j153"/></joint>
<link name="l155"/>
<joint name="j155" type="revolute"><parent link="l154"/><child link="l155"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j154"/></joint>
<link name="l156"/>
<joint name="j156" type="revolute"><parent link="l155"/><child link="l156"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j155"/></joint>
<link name="l157"/>
<joint name="j157" type="revolute"><parent link="l156"/><child link="l157"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j156"/></joint>
<link name="l158"/>
<joint name="j158" type="revolute"><parent link="l157"/><child link="l158"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j157"/></joint>
<link name="l159"/>
<joint name="j159" type="revolute"><parent link="l158"/><child link="l159"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j158"/></joint>
<link name="l160"/>
<joint name="j160" type="revolute"><parent link="l159"/><child link="l160"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j159"/></joint>
<link name="l161"/>
<joint name="j161" type="revolute"><parent link="l160"/><child link="l161"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j160"/></joint>
<link name="l162"/>
<joint name="j162" type="revolute"><parent link="l161"/><child link="l162"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j161"/></joint>
<link name="l163"/>
<joint name="j163" type="revolute"><parent link="l162"/><child link="l163"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j162"/></joint>
<link name="l164"/>
<joint name="j164" type="revolute"><parent link="l163"/><child link="l164"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j163"/></joint>
<link name="l165"/>
<joint name="j165" type="revolute"><parent link="l164"/><child link="l165"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j164"/></joint>
<link name="l166"/>
<joint name="j166" type="revolute"><parent link="l165"/><child link="l166"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j165"/></joint>
<link name="l167"/>
<joint name="j167" type="revolute"><parent link="l166"/><child link="l167"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j166"/></joint>
<link name="l168"/>
<joint name="j168" type="revolute"><parent link="l167"/><child link="l168"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j167"/></joint>
<link name="l169"/>
<joint name="j169" type="revolute"><parent link="l168"/><child link="l169"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j168"/></joint>
<link name="l170"/>
<joint name="j170" type="revolute"><parent link="l169"/><child link="l170"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j169"/></joint>
<link name="l171"/>
<joint name="j171" type="revolute"><parent link="l170"/><child link="l171"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j170"/></joint>
<link name="l172"/>
<joint name="j172" type="revolute"><parent link="l171"/><child link="l172"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j171"/></joint>
<link name="l173"/>
<joint name="j173" type="revolute"><parent link="l172"/><child link="l173"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j172"/></joint>
<link name="l174"/>
<joint name="j174" type="revolute"><parent link="l173"/><child link="l174"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j173"/></joint>
<link name="l175"/>
<joint name="j175" type="revolute"><parent link="l174"/><child link="l175"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j174"/></joint>
<link name="l176"/>
<joint name="j176" type="revolute"><parent link="l175"/><child link="l176"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j175"/></joint>
<link name="l177"/>
<joint name="j177" type="revolute"><parent link="l176"/><child link="l177"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j176"/></joint>
<link name="l178"/>
<joint name="j178" type="revolute"><parent link="l177"/><child link="l178"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j177"/></joint>
<link name="l179"/>
<joint name="j179" type="revolute"><parent link="l178"/><child link="l179"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j178"/></joint>
<link name="l180"/>
<joint name="j180" type="revolute"><parent link="l179"/><child link="l180"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j179"/></joint>
<link name="l181"/>
<joint name="j181" type="revolute"><parent link="l180"/><child link="l181"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j180"/></joint>
<link name="l182"/>
<joint name="j182" type="revolute"><parent link="l181"/><child link="l182"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j181"/></joint>
<link name="l183"/>
<joint name="j183" type="revolute"><parent link="l182"/><child link="l183"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j182"/></joint>
<link name="l184"/>
<joint name="j184" type="revolute"><parent link="l183"/><child link="l184"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j183"/></joint>
<link name="l185"/>
<joint name="j185" type="revolute"><parent link="l184"/><child link="l185"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j184"/></joint>
<link name="l186"/>
<joint name="j186" type="revolute"><parent link="l185"/><child link="l186"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j185"/></joint>
<link name="l187"/>
<joint name="j187" type="revolute"><parent link="l186"/><child link="l187"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j186"/></joint>
<link name="l188"/>
<joint name="j188" type="revolute"><parent link="l187"/><child link="l188"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j187"/></joint>
<link name="l189"/>
<joint name="j189" type="revolute"><parent link="l188"/><child link="l189"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j188"/></joint>
<link name="l190"/>
<joint name="j190" type="revolute"><parent link="l189"/><child link="l190"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j189"/></joint>
<link name="l191"/>
<joint name="j191" type="revolute"><parent link="l190"/><child link="l191"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j190"/></joint>
<link name="l192"/>
<joint name="j192" type="revolute"><parent link="l191"/><child link="l192"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j191"/></joint>
<link name="l193"/>
<joint name="j193" type="revolute"><parent link="l192"/><child link="l193"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j192"/></joint>
<link name="l194"/>
<joint name="j194" type="revolute"><parent link="l193"/><child link="l194"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j193"/></joint>
<link name="l195"/>
<joint name="j195" type="revolute"><parent link="l194"/><child link="l195"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j194"/></joint>
<link name="l196"/>
<joint name="j196" type="revolute"><parent link="l195"/><child link="l196"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j195"/></joint>
<link name="l197"/>
<joint name="j197" type="revolute"><parent link="l196"/><child link="l197"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j196"/></joint>
<link name="l198"/>
<joint name="j198" type="revolute"><parent link="l197"/><child link="l198"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j197"/></joint>
<link name="l199"/>
<joint name="j199" type="revolute"><parent link="l198"/><child link="l199"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j198"/></joint>
<link name="l200"/>
<joint name="j200" type="revolute"><parent link="l199"/><child link="l200"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j199"/></joint>
<link name="l201"/>
<joint name="j201" type="revolute"><parent link="l200"/><child link="l201"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j200"/></joint>
<link name="l202"/>
<joint name="j202" type="revolute"><parent link="l201"/><child link="l202"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j201"/></joint>
<link name="l203"/>
<joint name="j203" type="revolute"><parent link="l202"/><child link="l203"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j202"/></joint>
<link name="l204"/>
<joint name="j204" type="revolute"><parent link="l203"/><child link="l204"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j203"/></joint>
<link name="l205"/>
<joint name="j205" type="revolute"><parent link="l204"/><child link="l205"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j204"/></joint>
<link name="l206"/>
<joint name="j206" type="revolute"><parent link="l205"/><child link="l206"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j205"/></joint>
<link name="l207"/>
<joint name="j207" type="revolute"><parent link="l206"/><child link="l207"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j206"/></joint>
<link name="l208"/>
<joint name="j208" type="revolute"><parent link="l207"/><child link="l208"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j207"/></joint>
<link name="l209"/>
<joint name="j209" type="revolute"><parent link="l208"/><child link="l209"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j208"/></joint>
<link name="l210"/>
<joint name="j210" type="revolute"><parent link="l209"/><child link="l210"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j209"/></joint>
<link name="l211"/>
<joint name="j211" type="revolute"><parent link="l210"/><child link="l211"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j210"/></joint>
<link name="l212"/>
<joint name="j212" type="revolute"><parent link="l211"/><child link="l212"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j211"/></joint>
<link name="l213"/>
<joint name="j213" type="revolute"><parent link="l212"/><child link="l213"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j212"/></joint>
<link name="l214"/>
<joint name="j214" type="revolute"><parent link="l213"/><child link="l214"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j213"/></joint>
<link name="l215"/>
<joint name="j215" type="revolute"><parent link="l214"/><child link="l215"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j214"/></joint>
<link name="l216"/>
<joint name="j216" type="revolute"><parent link="l215"/><child link="l216"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j215"/></joint>
<link name="l217"/>
<joint name="j217" type="revolute"><parent link="l216"/><child link="l217"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j216"/></joint>
<link name="l218"/>
<joint name="j218" type="revolute"><parent link="l217"/><child link="l218"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j217"/></joint>
<link name="l219"/>
<joint name="j219" type="revolute"><parent link="l218"/><child link="l219"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j218"/></joint>
<link name="l220"/>
<joint name="j220" type="revolute"><parent link="l219"/><child link="l220"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j219"/></joint>
<link name="l221"/>
<joint name="j221" type="revolute"><parent link="l220"/><child link="l221"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j220"/></joint>
<link name="l222"/>
<joint name="j222" type="revolute"><parent link="l221"/><child link="l222"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j221"/></joint>
<link name="l223"/>
<joint name="j223" type="revolute"><parent link="l222"/><child link="l223"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j222"/></joint>
<link name="l224"/>
<joint name="j224" type="revolute"><parent link="l223"/><child link="l224"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j223"/></joint>
<link name="l225"/>
<joint name="j225" type="revolute"><parent link="l224"/><child link="l225"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j224"/></joint>
<link name="l226"/>
<joint name="j226" type="revolute"><parent link="l225"/><child link="l226"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j225"/></joint>
<link name="l227"/>
<joint name="j227" type="revolute"><parent link="l226"/><child link="l227"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j226"/></joint>
<link name="l228"/>
<joint name="j228" type="revolute"><parent link="l227"/><child link="l228"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j227"/></joint>
<link name="l229"/>
<joint name="j229" type="revolute"><parent link="l228"/><child link="l229"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j228"/></joint>
<link name="l230"/>
<joint name="j230" type="revolute"><parent link="l229"/><child link="l230"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j229"/></joint>
<link name="l231"/>
<joint name="j231" type="revolute"><parent link="l230"/><child link="l231"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j230"/></joint>
<link name="l232"/>
<joint name="j232" type="revolute"><parent link="l231"/><child link="l232"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j231"/></joint>
<link name="l233"/>
<joint name="j233" type="revolute"><parent link="l232"/><child link="l233"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j232"/></joint>
<link name="l234"/>
<joint name="j234" type="revolute"><parent link="l233"/><child link="l234"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j233"/></joint>
<link name="l235"/>
<joint name="j235" type="revolute"><parent link="l234"/><child link="l235"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j234"/></joint>
<link name="l236"/>
<joint name="j236" type="revolute"><parent link="l235"/><child link="l236"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j235"/></joint>
<link name="l237"/>
<joint name="j237" type="revolute"><parent link="l236"/><child link="l237"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j236"/></joint>
<link name="l238"/>
<joint name="j238" type="revolute"><parent link="l237"/><child link="l238"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j237"/></joint>
<link name="l239"/>
<joint name="j239" type="revolute"><parent link="l238"/><child link="l239"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j238"/></joint>
<link name="l240"/>
<joint name="j240" type="revolute"><parent link="l239"/><child link="l240"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j239"/></joint>
<link name="l241"/>
<joint name="j241" type="revolute"><parent link="l240"/><child link="l241"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j240"/></joint>
<link name="l242"/>
<joint name="j242" type="revolute"><parent link="l241"/><child link="l242"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j241"/></joint>
<link name="l243"/>
<joint name="j243" type="revolute"><parent link="l242"/><child link="l243"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j242"/></joint>
<link name="l244"/>
<joint name="j244" type="revolute"><parent link="l243"/><child link="l244"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j243"/></joint>
<link name="l245"/>
<joint name="j245" type="revolute"><parent link="l244"/><child link="l245"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j244"/></joint>
<link name="l246"/>
<joint name="j246" type="revolute"><parent link="l245"/><child link="l246"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j245"/></joint>
<link name="l247"/>
<joint name="j247" type="revolute"><parent link="l246"/><child link="l247"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j246"/></joint>
<link name="l248"/>
<joint name="j248" type="revolute"><parent link="l247"/><child link="l248"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j247"/></joint>
<link name="l249"/>
<joint name="j249" type="revolute"><parent link="l248"/><child link="l249"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j248"/></joint>
<link name="l250"/>
<joint name="j250" type="revolute"><parent link="l249"/><child link="l250"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j249"/></joint>
<link name="l251"/>
<joint name="j251" type="revolute"><parent link="l250"/><child link="l251"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j250"/></joint>
<link name="l252"/>
<joint name="j252" type="revolute"><parent link="l251"/><child link="l252"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j251"/></joint>
<link name="l253"/>
<joint name="j253" type="revolute"><parent link="l252"/><child link="l253"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j252"/></joint>
<link name="l254"/>
<joint name="j254" type="revolute"><parent link="l253"/><child link="l254"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j253"/></joint>
<link name="l255"/>
<joint name="j255" type="revolute"><parent link="l254"/><child link="l255"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j254"/></joint>
<link name="l256"/>
<joint name="j256" type="revolute"><parent link="l255"/><child link="l256"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j255"/></joint>
<link name="l257"/>
<joint name="j257" type="revolute"><parent link="l256"/><child link="l257"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j256"/></joint>
<link name="l258"/>
<joint name="j258" type="revolute"><parent link="l257"/><child link="l258"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j257"/></joint>
<link name="l259"/>
<joint name="j259" type="revolute"><parent link="l258"/><child link="l259"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j258"/></joint>
<link name="l260"/>
<joint name="j260" type="revolute"><parent link="l259"/><child link="l260"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j259"/></joint>
<link name="l261"/>
<joint name="j261" type="revolute"><parent link="l260"/><child link="l261"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j260"/></joint>
<link name="l262"/>
<joint name="j262" type="revolute"><parent link="l261"/><child link="l262"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j261"/></joint>
<link name="l263"/>
<joint name="j263" type="revolute"><parent link="l262"/><child link="l263"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j262"/></joint>
<link name="l264"/>
<joint name="j264" type="revolute"><parent link="l263"/><child link="l264"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j263"/></joint>
<link name="l265"/>
<joint name="j265" type="revolute"><parent link="l264"/><child link="l265"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j264"/></joint>
<link name="l266"/>
<joint name="j266" type="revolute"><parent link="l265"/><child link="l266"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j265"/></joint>
<link name="l267"/>
<joint name="j267" type="revolute"><parent link="l266"/><child link="l267"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j266"/></joint>
<link name="l268"/>
<joint name="j268" type="revolute"><parent link="l267"/><child link="l268"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j267"/></joint>
<link name="l269"/>
<joint name="j269" type="revolute"><parent link="l268"/><child link="l269"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j268"/></joint>
<link name="l270"/>
<joint name="j270" type="revolute"><parent link="l269"/><child link="l270"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j269"/></joint>
<link name="l271"/>
<joint name="j271" type="revolute"><parent link="l270"/><child link="l271"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j270"/></joint>
<link name="l272"/>
<joint name="j272" type="revolute"><parent link="l271"/><child link="l272"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j271"/></joint>
<link name="l273"/>
<joint name="j273" type="revolute"><parent link="l272"/><child link="l273"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j272"/></joint>
<link name="l274"/>
<joint name="j274" type="revolute"><parent link="l273"/><child link="l274"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j273"/></joint>
<link name="l275"/>
<joint name="j275" type="revolute"><parent link="l274"/><child link="l275"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j274"/></joint>
<link name="l276"/>
<joint name="j276" type="revolute"><parent link="l275"/><child link="l276"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j275"/></joint>
<link name="l277"/>
<joint name="j277" type="revolute"><parent link="l276"/><child link="l277"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j276"/></joint>
<link name="l278"/>
<joint name="j278" type="revolute"><parent link="l277"/><child link="l278"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j277"/></joint>
<link name="l279"/>
<joint name="j279" type="revolute"><parent link="l278"/><child link="l279"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j278"/></joint>
<link name="l280"/>
<joint name="j280" type="revolute"><parent link="l279"/><child link="l280"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j279"/></joint>
<link name="l281"/>
<joint name="j281" type="revolute"><parent link="l280"/><child link="l281"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j280"/></joint>
<link name="l282"/>
<joint name="j282" type="revolute"><parent link="l281"/><child link="l282"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j281"/></joint>
<link name="l283"/>
<joint name="j283" type="revolute"><parent link="l282"/><child link="l283"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j282"/></joint>
<link name="l284"/>
<joint name="j284" type="revolute"><parent link="l283"/><child link="l284"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j283"/></joint>
<link name="l285"/>
<joint name="j285" type="revolute"><parent link="l284"/><child link="l285"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j284"/></joint>
<link name="l286"/>
<joint name="j286" type="revolute"><parent link="l285"/><child link="l286"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j285"/></joint>
<link name="l287"/>
<joint name="j287" type="revolute"><parent link="l286"/><child link="l287"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j286"/></joint>
<link name="l288"/>
<joint name="j288" type="revolute"><parent link="l287"/><child link="l288"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j287"/></joint>
<link name="l289"/>
<joint name="j289" type="revolute"><parent link="l288"/><child link="l289"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j288"/></joint>
<link name="l290"/>
<joint name="j290" type="revolute"><parent link="l289"/><child link="l290"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j289"/></joint>
<link name="l291"/>
<joint name="j291" type="revolute"><parent link="l290"/><child link="l291"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j290"/></joint>
<link name="l292"/>
<joint name="j292" type="revolute"><parent link="l291"/><child link="l292"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j291"/></joint>
<link name="l293"/>
<joint name="j293" type="revolute"><parent link="l292"/><child link="l293"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j292"/></joint>
<link name="l294"/>
<joint name="j294" type="revolute"><parent link="l293"/><child link="l294"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j293"/></joint>
<link name="l295"/>
<joint name="j295" type="revolute"><parent link="l294"/><child link="l295"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j294"/></joint>
<link name="l296"/>
<joint name="j296" type="revolute"><parent link="l295"/><child link="l296"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j295"/></joint>
<link name="l297"/>
<joint name="j297" type="revolute"><parent link="l296"/><child link="l297"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j296"/></joint>
<link name="l298"/>
<joint name="j298" type="revolute"><parent link="l297"/><child link="l298"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j297"/></joint>
<link name="l299"/>
<joint name="j299" type="revolute"><parent link="l298"/><child link="l299"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j298"/></joint>
</robot>
