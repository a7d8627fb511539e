<?xml version="1.0" encoding="UTF-8"?>
<!-- FMI 3.0 terminals and icon of HalfVehicleRoll (packaged as terminalsAndIcons/terminalsAndIcons.xml
     beside icon.png and icon.svg). Each terminal groups the variables one neighbour connects: the
     road under each wheel, the body's motion (a controller reads part of it: a bus), and the
     actuator forces. Member names are the variable names, as FMI 3.0 suggests for flat names, so
     RoadProfile's and Skyhook's variables of the same names match. build.rs checks that every
     member names a variable of modelDescription.xml. -->
<fmiTerminalsAndIcons fmiVersion="3.0">
  <GraphicalRepresentation>
    <CoordinateSystem x1="-100" y1="-100" x2="100" y2="100" suggestedScalingFactorTo_mm="0.1"/>
    <Icon x1="-100" y1="-100" x2="100" y2="100"/>
  </GraphicalRepresentation>
  <Terminals>
    <Terminal name="leftWheel" matchingRule="plug" description="The road under the left tyre: its height and rate">
      <TerminalMemberVariable variableName="z0l" memberName="z0l" variableKind="signal"/>
      <TerminalMemberVariable variableName="dz0l" memberName="dz0l" variableKind="signal"/>
    </Terminal>
    <Terminal name="rightWheel" matchingRule="plug" description="The road under the right tyre: its height and rate">
      <TerminalMemberVariable variableName="z0r" memberName="z0r" variableKind="signal"/>
      <TerminalMemberVariable variableName="dz0r" memberName="dz0r" variableKind="signal"/>
    </Terminal>
    <Terminal name="body" matchingRule="bus" description="The body's heave and roll and their rates">
      <TerminalMemberVariable variableName="zv" memberName="zv" variableKind="signal"/>
      <TerminalMemberVariable variableName="theta_v" memberName="theta_v" variableKind="signal"/>
      <TerminalMemberVariable variableName="zv_dot" memberName="zv_dot" variableKind="signal"/>
      <TerminalMemberVariable variableName="theta_v_dot" memberName="theta_v_dot" variableKind="signal"/>
    </Terminal>
    <Terminal name="actuators" matchingRule="plug" description="The actuator forces at the left and right spring">
      <TerminalMemberVariable variableName="Fa_l" memberName="Fa_l" variableKind="signal"/>
      <TerminalMemberVariable variableName="Fa_r" memberName="Fa_r" variableKind="signal"/>
    </Terminal>
  </Terminals>
</fmiTerminalsAndIcons>
