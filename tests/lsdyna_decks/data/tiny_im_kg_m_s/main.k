$ parafsi <version> LS-DYNA keyword deck
$ case id: paper_dgb_im
$ unit system: kg-m-s (mass kg, length m, time s, force N, pressure Pa)
$ checksum: sha256 of all deck files, with the digest below zeroed
$ sha256 <digest>
$ includes: structure.k air.k
$ case kind: infinite_mass
*KEYWORD
*TITLE
parafsi infinite mass inflation: paper_dgb_im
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
                                                               101325.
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
     1.e-4     1.e-4     1.e-4     1.e-4
*MAT_FABRIC
$#     mid        ro        ea        eb                prba      prca
         1      533.     4.3e8     4.3e8                0.14      0.14
$#     gab                           cse        el       prl    lratio      damp
     1.5e7                            1.                                    0.05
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
     1.e-4     1.e-4     1.e-4     1.e-4
*MAT_FABRIC
$#     mid        ro        ea        eb                prba      prca
         2      533.     4.3e8     4.3e8                0.14      0.14
$#     gab                           cse        el       prl    lratio      damp
     1.5e7                            1.                                    0.05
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
                                   4.e-6        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
         4     1140.      2.e9
*PART
radial seam tapes from skirt to vent (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         3         3         3
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
         3         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                 2.54e-5        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
         3 393.70079 3.67766e8
*PART
ring tapes: vent band + disk edge + band top + skirt (cable)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
        10        10        10
*SECTION_BEAM
$#   secid    elform      shrf   qr/irid       cst     scoor       nsm     naupd
        10         6
$#     vol      iner       cid        ca    offset     rrcon     srcon     trcon
                                 2.54e-5        0.
*MAT_CABLE_DISCRETE_BEAM
$#     mid        ro         e      lcid        f0    tmaxf0     tramp     iread
        10 393.70079 3.67766e8
*DAMPING_PART_STIFFNESS
$#     pid      coef
         4       0.1
*DAMPING_PART_STIFFNESS
$#     pid      coef
         3       0.1
*DAMPING_PART_STIFFNESS
$#     pid      coef
        10       0.1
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
         6     1.225
*EOS_LINEAR_POLYNOMIAL
$#   eosid        c0        c1        c2        c3        c4        c5        c6
         6        0.        0.        0.        0.       0.4       0.4        0.
$#      e0        v0
  253312.5        1.
*ALE_MULTI-MATERIAL_GROUP
$#     sid    idtype
         2         0
*SET_PART_LIST_TITLE
air (every air part)
$#     sid       da1       da2       da3       da4    solver
         2
         6         8
*PART
air ambient pressure outflow layer (AET 3)
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         8         8         6         6         6
*SECTION_SOLID
$#   secid    elform       aet                                  cohoff   gaskett
         8        11         3
*BOUNDARY_AMBIENT_EOS
$#     pid       lc1       lc2
         8         9        10
*DEFINE_CURVE_TITLE
ambient internal energy per reference volume E0
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         9
$#                a1                  o1
                  0. 2.5331250000000e+05
 1.0000000000000e+01 2.5331250000000e+05
*DEFINE_CURVE_TITLE
ambient relative volume (1: rho0)
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
        10
$#                a1                  o1
                  0. 1.0000000000000e+00
 1.0000000000000e+01 1.0000000000000e+00
*DEFINE_CURVE_TITLE
cloth leakage 100 cfm/ft2 at 124.54 Pa: velocity vs pressure difference
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
        13
$#                a1                  o1
                  0.                  0.
 2.0040020000000e+03 8.1743457202505e+00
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
                         0.001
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
*BOUNDARY_SPC_SET
$#    nsid       cid      dofx      dofy      dofz     dofrx     dofry     dofrz
         1                   1         1         1
*DEFINE_CURVE_TITLE
inflow velocity x (ramp 0.01 s)
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         5
$#                a1                  o1
                  0.                  0.
 1.0000000000000e-02 5.6819428607388e+00
 1.0000000000000e+01 5.6819428607388e+00
*BOUNDARY_PRESCRIBED_MOTION_SET
$#    nsid       dof       vad      lcid        sf       vid     death     birth
         2         1         0         5        1.
*DEFINE_CURVE_TITLE
inflow velocity y (ramp 0.01 s)
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         6
$#                a1                  o1
                  0.                  0.
 1.0000000000000e-02                  0.
 1.0000000000000e+01                  0.
*BOUNDARY_PRESCRIBED_MOTION_SET
$#    nsid       dof       vad      lcid        sf       vid     death     birth
         2         2         0         6        1.
*DEFINE_CURVE_TITLE
inflow velocity z (ramp 0.01 s)
$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         7
$#                a1                  o1
                  0.                  0.
 1.0000000000000e-02 2.8029904126260e+01
 1.0000000000000e+01 2.8029904126260e+01
*BOUNDARY_PRESCRIBED_MOTION_SET
$#    nsid       dof       vad      lcid        sf       vid     death     birth
         2         3         0         7        1.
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
*DATABASE_SPCFORC
$#      dt    binary      lcur     ioopt
     0.001         3
*DATABASE_HISTORY_NODE
        17         1         2         3         4         9        10        11
        12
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
