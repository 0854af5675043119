<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="VehicleBridge" guid="{07f70e7b-cf58-2074-dd75-221ec89206da}" description="Vehicle-bridge interaction with braking and acceleration (Ju &amp; Lin 2007): 2-D frame bridge, two-axle 7-DOF vehicle, moving wheel elements" generationTool="vehicle_bridge 0.1.0 gen_model_description" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="VehicleBridge" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="2" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m4">
      <BaseUnit m="4"/>
    </Unit>
    <Unit name="cycle/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State-machine transitions and simulation (re)builds"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal (always logged)"/>
    <Category name="logAll" description="All messages"/>
    <Category name="logFmiCalls" description="Every FMI function call with its arguments"/>
    <Category name="logSolver" description="Solver diagnostics: substeps, factorizations, steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.5" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="bridge.nSpans" valueReference="0" description="Number of spans (&gt;= 1); there are nSpans + 1 piers" causality="parameter" variability="fixed" initial="exact">
      <Integer start="3"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.spanLength" valueReference="1" description="Span length" causality="parameter" variability="fixed" initial="exact">
      <Real start="40.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.pierHeight" valueReference="2" description="Pier height from base to deck" causality="parameter" variability="fixed" initial="exact">
      <Real start="15.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.elementsPerSpan" valueReference="3" description="Equal deck elements per span (&gt;= 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="6"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.elementsPerPier" valueReference="4" description="Equal elements per pier (&gt;= 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="4"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.E" valueReference="5" description="Deck Young&apos;s modulus" causality="parameter" variability="fixed" initial="exact">
      <Real start="200000000000.0" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.A" valueReference="6" description="Deck cross-section area" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.I" valueReference="7" description="Deck second moment of area" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="m4"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.massPerLength" valueReference="8" description="Deck mass per length" causality="parameter" variability="fixed" initial="exact">
      <Real start="4000.0" unit="kg/m"/>
    </ScalarVariable>
    <ScalarVariable name="bridge.dampingRatio" valueReference="9" description="Rayleigh damping ratio on the first two natural frequencies (&gt;= 0, &lt; 1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pier.E" valueReference="10" description="Pier Young&apos;s modulus" causality="parameter" variability="fixed" initial="exact">
      <Real start="200000000000.0" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="pier.A" valueReference="11" description="Pier cross-section area" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="pier.I" valueReference="12" description="Pier second moment of area" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="m4"/>
    </ScalarVariable>
    <ScalarVariable name="pier.massPerLength" valueReference="13" description="Pier mass per length" causality="parameter" variability="fixed" initial="exact">
      <Real start="4000.0" unit="kg/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m1" valueReference="14" description="Front wheel mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000.0" unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m2" valueReference="15" description="Rear wheel mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000.0" unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m3" valueReference="16" description="Body mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="18000.0" unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.I" valueReference="17" description="Body pitch moment of inertia" causality="parameter" variability="fixed" initial="exact">
      <Real start="100000.0" unit="kg.m2"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.D1" valueReference="18" description="Body centre to front axle" causality="parameter" variability="fixed" initial="exact">
      <Real start="7.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.D2" valueReference="19" description="Body centre to rear axle" causality="parameter" variability="fixed" initial="exact">
      <Real start="7.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.Hc" valueReference="20" description="Suspension attachment height below the body centre" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.k1" valueReference="21" description="Front vertical suspension stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="8000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.k2" valueReference="22" description="Rear vertical suspension stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="8000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.kx1" valueReference="23" description="Front longitudinal suspension stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="8000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.kx2" valueReference="24" description="Rear longitudinal suspension stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="8000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.c1" valueReference="25" description="Front vertical suspension damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="20000.0" unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.c2" valueReference="26" description="Rear vertical suspension damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="20000.0" unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.cx1" valueReference="27" description="Front longitudinal suspension damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="20000.0" unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.cx2" valueReference="28" description="Rear longitudinal suspension damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="20000.0" unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.K1" valueReference="29" description="Front vertical contact stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="38500000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.K2" valueReference="30" description="Rear vertical contact stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="38500000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.K1x" valueReference="31" description="Front longitudinal contact stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="38500000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.K2x" valueReference="32" description="Rear longitudinal contact stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="38500000000.0" unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.v0" valueReference="33" description="Initial speed (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="30.0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.x0" valueReference="34" description="Initial front-axle position (0 = just entering the deck)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact.continuous" valueReference="35" description="Contact forces continuous across the deck ends (false = the paper&apos;s literal switching)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="36" description="Gravity, on the vehicle masses only" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.81" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="solver.dt" valueReference="37" description="Newmark time step; communication steps are split into substeps of at most dt" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="solver.beta" valueReference="38" description="Newmark beta" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="solver.gamma" valueReference="39" description="Newmark gamma" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[1].x" valueReference="40" description="Position of deck sensor 1 along the deck (0 ..= deck length)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[2].x" valueReference="41" description="Position of deck sensor 2 along the deck (0 ..= deck length)" causality="parameter" variability="fixed" initial="exact">
      <Real start="60.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[3].x" valueReference="42" description="Position of deck sensor 3 along the deck (0 ..= deck length)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[4].x" valueReference="43" description="Position of deck sensor 4 along the deck (0 ..= deck length)" causality="parameter" variability="fixed" initial="exact">
      <Real start="120.0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="road.profileFile" valueReference="44" description="Road profile: two-column CSV x,r (m, m; &apos;#&apos; comments), a file name relative to the FMU&apos;s resources folder or an absolute file URI; empty = no table" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="road.Gd" valueReference="45" description="ISO 8608 displacement PSD Gd(n0 = 0.1 cycle/m) of a random road profile; 0 = none (exclusive with road.profileFile)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="road.seed" valueReference="46" description="Seed of the random road profile (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="road.nMin" valueReference="47" description="Lowest spatial frequency of the random road profile" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="cycle/m"/>
    </ScalarVariable>
    <ScalarVariable name="road.nMax" valueReference="48" description="Highest spatial frequency of the random road profile" causality="parameter" variability="fixed" initial="exact">
      <Real start="10.0" unit="cycle/m"/>
    </ScalarVariable>
    <ScalarVariable name="a0" valueReference="49" description="Averaged vehicle acceleration; negative = braking" causality="input" variability="continuous">
      <Real start="0.0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.x" valueReference="50" description="Front-axle position" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.v" valueReference="51" description="Vehicle speed (&gt;= 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.a" valueReference="52" description="Effective averaged acceleration: a0, or 0 while stopped with a0 &lt;= 0 (direct feedthrough of a0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.v3" valueReference="53" description="Body-centre vertical displacement (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.a3" valueReference="54" description="Body-centre vertical acceleration (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.phi" valueReference="55" description="Body pitch (nose-up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.v1" valueReference="56" description="Front wheel vertical displacement (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.v2" valueReference="57" description="Rear wheel vertical displacement (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.u3" valueReference="58" description="Body longitudinal displacement relative to the averaged motion (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.u1" valueReference="59" description="Front wheel longitudinal displacement relative to the averaged motion (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.u2" valueReference="60" description="Rear wheel longitudinal displacement relative to the averaged motion (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact.R1" valueReference="61" description="Front vertical contact force, compression positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact.R2" valueReference="62" description="Rear vertical contact force, compression positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact.R1x" valueReference="63" description="Front longitudinal force of the wheel on the road (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact.R2x" valueReference="64" description="Rear longitudinal force of the wheel on the road (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[1].w" valueReference="65" description="Deck vertical displacement at sensor 1 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[1].u" valueReference="66" description="Deck longitudinal displacement at sensor 1 (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[1].a" valueReference="67" description="Deck vertical acceleration at sensor 1 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[1].M" valueReference="68" description="Deck bending moment at sensor 1 (sagging positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[2].w" valueReference="69" description="Deck vertical displacement at sensor 2 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[2].u" valueReference="70" description="Deck longitudinal displacement at sensor 2 (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[2].a" valueReference="71" description="Deck vertical acceleration at sensor 2 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[2].M" valueReference="72" description="Deck bending moment at sensor 2 (sagging positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[3].w" valueReference="73" description="Deck vertical displacement at sensor 3 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[3].u" valueReference="74" description="Deck longitudinal displacement at sensor 3 (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[3].a" valueReference="75" description="Deck vertical acceleration at sensor 3 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[3].M" valueReference="76" description="Deck bending moment at sensor 3 (sagging positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[4].w" valueReference="77" description="Deck vertical displacement at sensor 4 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[4].u" valueReference="78" description="Deck longitudinal displacement at sensor 4 (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[4].a" valueReference="79" description="Deck vertical acceleration at sensor 4 (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor[4].M" valueReference="80" description="Deck bending moment at sensor 4 (sagging positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="pier[1].V" valueReference="81" description="Base shear of pier 1 at x = 0 (+X, force of the foundation on the pier)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="pier[1].M" valueReference="82" description="Base moment of pier 1 at x = 0 (counter-clockwise about Y)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="pier[2].V" valueReference="83" description="Base shear of pier 2 at x = spanLength (+X)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="pier[2].M" valueReference="84" description="Base moment of pier 2 at x = spanLength" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="pier[3].V" valueReference="85" description="Base shear of pier 3 at x = 2 spanLength (+X); 0 when nSpans &lt; 2 (no such pier)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="pier[3].M" valueReference="86" description="Base moment of pier 3 at x = 2 spanLength; 0 when nSpans &lt; 2 (no such pier)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="pier[4].V" valueReference="87" description="Base shear of pier 4 at x = 3 spanLength (+X); 0 when nSpans &lt; 3 (no such pier)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="pier[4].M" valueReference="88" description="Base moment of pier 4 at x = 3 spanLength; 0 when nSpans &lt; 3 (no such pier)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="solver.bridge" valueReference="89" description="Bridge model: &quot;fe&quot; (every finite-element DOF) or &quot;modal&quot; (its lowest natural modes, solver.modes or solver.fMax)" causality="parameter" variability="fixed" initial="exact">
      <String start="fe"/>
    </ScalarVariable>
    <ScalarVariable name="solver.modes" valueReference="90" description="Modal bridge: the number of lowest modes kept (1 ..= 2000; 0 = choose by solver.fMax)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.fMax" valueReference="91" description="Modal bridge: keep every mode up to this natural frequency (0 = choose by solver.modes)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="solver.modalIntegration" valueReference="92" description="How the bridge is stepped in time: &quot;newmark&quot; (the paper&apos;s scheme), &quot;exact&quot; (in its modes, each with omega*dt &lt;= 1 by its exact response to a load linear over the step: no period error; a finite-element bridge of at most 500 free DOFs in all its modes) or &quot;auto&quot; (exact where the modes are at hand: a modal bridge, or a finite-element one of at most 500 free DOFs)" causality="parameter" variability="fixed" initial="exact">
      <String start="auto"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies="50" dependenciesKind="dependent"/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
