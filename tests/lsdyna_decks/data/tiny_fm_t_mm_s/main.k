$ parafsi <version> LS-DYNA keyword deck
$ case id: paper_dgb_fm
$ unit system: t-mm-s (mass t, length mm, time s, force N, pressure MPa)
$ checksum: sha256 of all deck files, with the digest below zeroed
$ sha256 <digest>
$ includes: structure.k air.k
$ case kind: finite_mass
*KEYWORD
*TITLE
parafsi finite mass inflation: paper_dgb_fm
*CONTROL_TERMINATION
$#  endtim    endcyc     dtmin    endeng    endmas     nosol
        1.
*CONTROL_TIMESTEP
$#  dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
                0.67
*CONTROL_ALE
$#     dct      nadv      meth      afac      bfac      cfac      dfac      efac
        -1         1         2       -1.
$#   start       end     aafac     vfact      prit       ebc      pref   nsidebc
                                                              0.101325
$#    ncpl      nbkt    imascl    checkr    beamin   mmgpref    pdifmx   dtmufac

$# optimpp    ialedr    bndflx    minmas
         1
*CONTROL_ENERGY
$#    hgen      rwen    slnten     rylen     irgen     maten     drlen     disen
         2         2         2         2
*CONTROL_BULK_VISCOSITY
$#      q1        q2      type     btype    tstype
       1.5      0.06         1
*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS
$# overlap
         1
*PART
canopy disk (MAT_FABRIC membrane)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1
*SECTION_SHELL
$#   secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         1         9                   1
$#      t1        t2        t3        t4      nloc     marea      idof    edgset
       0.1       0.1       0.1       0.1
*MAT_FABRIC
$#     mid        ro        ea        eb                prba      prca
         1  5.33e-10      430.      430.                0.14      0.14
$#     gab                           cse        el       prl    lratio      damp
       15.                            1.                                    0.05
$#    aopt       flc       fac       ela      lnrc      form     fvopt    tsrfac
        0.                                                 0         0
$#            rgbrth     a0ref        a1        a2        a3        x0        x1

$#      v1        v2        v3                                    beta    isrefg

*PART
canopy band (MAT_FABRIC membrane)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         2         2         2
*SECTION_SHELL
$#   secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         2         9                   1
$#      t1        t2        t3        t4      nloc     marea      idof    edgset
       0.1       0.1       0.1       0.1
*MAT_FABRIC
$#     mid        ro        ea        eb                prba      prca
         2  5.33e-10      430.      430.                0.14      0.14
$#     gab                           cse        el       prl    lratio      damp
       15.                            1.                                    0.05
$#    aopt       flc       fac       ela      lnrc      form     fvopt    tsrfac
        0.                                                 0         0
$#            rgbrth     a0ref        a1        a2        a3        x0        x1

$#      v1        v2        v3                                    beta    isrefg

*SET_PART_LIST_TITLE
canopy (disk and band)
$#     sid       da1       da2       da3       da4    solver
         1
         1         2
*PART
suspension lines (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         4         4         4
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
         4         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                      4.        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
         4   1.14e-9      2.e3
*PART
radial seam tapes from skirt to vent (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         3         3         3
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
         3         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                    25.4        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
         3 3.937e-10 367.76635
*PART
ring tapes: vent band + disk edge + band top + skirt (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
        10        10        10
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
        10         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                    25.4        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
        10 3.937e-10 367.76635
*PART
riser (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         7         7         7
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
         7         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                     96.        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
         7   1.14e-9      2.e3
*DAMPING_PART_STIFFNESS
$#     pid      coef
         4       0.1
*DAMPING_PART_STIFFNESS
$#     pid      coef
         3       0.1
*DAMPING_PART_STIFFNESS
$#     pid      coef
        10       0.1
*DAMPING_PART_STIFFNESS
$#     pid      coef
         7       0.1
*PART_INERTIA
payload (rigid cylinder with PART_INERTIA)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         5         5         5
$#      xc        yc        zc        tm      ircs    nodeid
        0.        0.     -650.       0.2
$#     ixx       ixy       ixz       iyy       iyz       izz
 11791.667        0.        0. 11791.667        0.     2250.
$#     vtx       vty       vtz       vrx       vry       vrz
        0.        0.   -28600.
*SECTION_SHELL
$#   secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         5         2
$#      t1        t2        t3        t4      nloc     marea      idof    edgset
        1.
*MAT_RIGID
$#     mid        ro         e        pr         n    couple         m     alias
         5 8.3333e-7     2.1e5       0.3
$#     cmo      con1      con2

$#  lco/a1        a2        a3        v1        v2        v3

*SET_NODE_LIST_TITLE
payload nodes
$#     sid       da1       da2       da3       da4    solver
         3
        22        23        24        25        26        27        28        29
        30
*HOURGLASS
$#    hgid       ihq        qm       ibq        q1        q2    qb/vdc        qw
         6         1     1.e-6
*PART
air (multi-material ALE)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         6         6         6         6         6
*SECTION_SOLID
$#   secid    elform       aet                                  cohoff   gaskett
         6        11
*MAT_NULL
$#     mid        ro        pc        mu     terod     cerod        ym        pr
         6 1.225e-12
*EOS_LINEAR_POLYNOMIAL
$#   eosid        c0        c1        c2        c3        c4        c5        c6
         6        0.        0.        0.        0.       0.4       0.4        0.
$#      e0        v0
 0.2533125        1.
*ALE_MULTI-MATERIAL_GROUP
$#     sid    idtype
         2         0
*SET_PART_LIST_TITLE
air (every air part)
$#     sid       da1       da2       da3       da4    solver
         2
         6
*DEFINE_CURVE_TITLE
cloth leakage 100 cfm/ft2 at 124.54 Pa: velocity vs pressure difference
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
        13
$#                a1                  o1
                  0.                  0.
 2.0040020000000e-03 8.1743457202505e+03
*CONSTRAINED_LAGRANGE_IN_SOLID
$# lstrsid    alesid  lstrstyp   alestyp     nquad     ctype     direc     mcoup
         1         6         0         1         2         4         2         0
$#   start       end      pfac      fric    frcmin      norm   normtyp      damp
        0.                 0.1                 0.3
$#       k      hmin      hmax     ileak     pleak   lcidpor     nvent  blockage
                                       2       0.1        13
$#  iboxid   ipenchk   intforc   ialesof    lagmul    pfacmm      thkf
                   1
*CONTACT_AUTOMATIC_SINGLE_SURFACE
$#    ssid      msid     sstyp     mstyp    sboxid    mboxid       spr       mpr
         1                   2
$#      fs        fd        dc        vc       vdc    penchk        bt        dt

$#     sfs       sfm       sst       mst      sfst      sfmt       fsf       vsf
                            1.
$#    soft    sofscl    lcidab    maxpar     sbopt     depth     bsort    frcfrq
         2
$#  penmax    thkopt    shlthk     snlog      isym     i2d3d    sldthk    sldstf

$#    igap    ignore    dprfac    dtstif     edgek              flangl
                   1
*SET_NODE_LIST_TITLE
confluence point
$#     sid       da1       da2       da3       da4    solver
         1
        17
*SET_PART_LIST_TITLE
structure (gravity and initial velocity)
$#     sid       da1       da2       da3       da4    solver
         3
         1         2         3         4        10         5         7
*INITIAL_VELOCITY_GENERATION
$#      id      styp     omega        vx        vy        vz     ivatn      icid
         3         1                  0.        0.   -28600.
$#      xc        yc        zc        nx        ny        nz     phase    irigid

*DEFINE_CURVE_TITLE
gravity Z component (positive: body force toward -Z)
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         2
$#                a1                  o1
                  0. 9.8066500000000e+03
 1.0000000000000e+01 9.8066500000000e+03
*LOAD_BODY_Z
$#    lcid        sf    lciddr        xc        yc        zc       cid
         2        1.
*LOAD_BODY_PARTS
$#    psid
         3
*ALE_REFERENCE_SYSTEM_GROUP
$#     sid     stype    prtype      prid    bctran     bcexp     bcrot    icoord
         2         0         4         3         0         7         7
$#      xc        yc        zc    explim      efac              frcpad     ieflg
        0.        0.     -650.
*BOUNDARY_NON_REFLECTING
$#    ssid        ad        as
         1
*DATABASE_BINARY_D3DUMP
$#    cycl
     1977.
*DATABASE_BINARY_D3PLOT
$#      dt      lcdt      beam     npltc    psetid
     0.002                                       2
*DATABASE_BINARY_D3PART
$#      dt      lcdt      beam     npltc    psetid
      0.02                                       2
*DATABASE_FSI
$#   dtout    binary
     0.001         3
$#dbfsi_id       sid   sidtype      swid    convid   ndsetid       cid
         1         1         0                             1
$#dbfsi_id       sid   sidtype      swid    convid   ndsetid       cid
         2         1         1
$#dbfsi_id       sid   sidtype      swid    convid   ndsetid       cid
         3         2         1
*DATABASE_GLSTAT
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_MATSUM
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_NODOUT
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_RBDOUT
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_HISTORY_NODE
        17         1         2         3         4         9        10        11
        12        30
*SET_BEAM_TITLE
line elements at the confluence point
$#     sid
         1
        14        16        18        20
*DATABASE_ELOUT
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_HISTORY_BEAM_SET
         1
*DATABASE_SECFORC
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_CROSS_SECTION_SET
$#    nsid      hsid      bsid      ssid      tsid      dsid        id     itype
         1                   1
*INCLUDE
structure.k
*INCLUDE
air.k
*END
