<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17 22:21:09 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <type-files value="clearway.typ.xml"/>
        <opendrive-files value="../roads/highway.xodr"/>
    </input>

    <output>
        <output-file value="highway.net.xml"/>
    </output>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" rectangularLaneCut="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,10000.00,0.00" origBoundary="0.00,0.00,10000.00,0.00" projParameter="!"/>

    <type id="border" priority="0" speed="1.39" disallow="all" discard="1" width="0.10"/>
    <type id="driving" priority="1" speed="33.33" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" width="3.50"/>
    <type id="entry" priority="1" speed="22.22" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" width="3.50"/>
    <type id="exit" priority="1" speed="22.22" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" width="3.50"/>
    <type id="median" priority="0" speed="1.39" disallow="all" discard="1" width="0.10"/>
    <type id="none" priority="0" speed="1.39" disallow="all" discard="1" width="1.00"/>
    <type id="offRamp" priority="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" width="3.50"/>
    <type id="onRamp" priority="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" width="3.50"/>
    <type id="parking" priority="0" speed="1.39" disallow="all" discard="1" width="2.50"/>
    <type id="restricted" priority="0" speed="13.89" disallow="all" discard="1" width="3.50"/>
    <type id="shoulder" priority="0" speed="1.39" disallow="all" discard="1" width="1.00"/>
    <type id="sidewalk" priority="0" speed="1.39" disallow="all" discard="1" width="2.00"/>

    <edge id=":1.begin_0" function="internal">
        <lane id=":1.begin_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="3.82" length="5.11" width="3.50" shape="0.00,1.75 -1.31,0.88 -1.75,0.00 -1.31,-0.88 0.00,-1.75"/>
    </edge>
    <edge id=":2.1_0" function="internal">
        <lane id=":2.1_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,8.75 2000.00,8.75"/>
        <lane id=":2.1_0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,5.25 2000.00,5.25"/>
        <lane id=":2.1_0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,1.75 2000.00,1.75"/>
    </edge>
    <edge id=":2.1_3" function="internal">
        <lane id=":2.1_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,-8.75 2000.00,-8.75"/>
        <lane id=":2.1_3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,-5.25 2000.00,-5.25"/>
        <lane id=":2.1_3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="2000.00,-1.75 2000.00,-1.75"/>
    </edge>
    <edge id=":3.2_0" function="internal">
        <lane id=":3.2_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,8.75 4000.00,8.75"/>
        <lane id=":3.2_0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,5.25 4000.00,5.25"/>
        <lane id=":3.2_0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,1.75 4000.00,1.75"/>
    </edge>
    <edge id=":3.2_3" function="internal">
        <lane id=":3.2_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,-8.75 4000.00,-8.75"/>
        <lane id=":3.2_3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,-5.25 4000.00,-5.25"/>
        <lane id=":3.2_3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="4000.00,-1.75 4000.00,-1.75"/>
    </edge>
    <edge id=":4.3_0" function="internal">
        <lane id=":4.3_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,8.75 6000.00,8.75"/>
        <lane id=":4.3_0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,5.25 6000.00,5.25"/>
        <lane id=":4.3_0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,1.75 6000.00,1.75"/>
    </edge>
    <edge id=":4.3_3" function="internal">
        <lane id=":4.3_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,-8.75 6000.00,-8.75"/>
        <lane id=":4.3_3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,-5.25 6000.00,-5.25"/>
        <lane id=":4.3_3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="6000.00,-1.75 6000.00,-1.75"/>
    </edge>
    <edge id=":5.4_0" function="internal">
        <lane id=":5.4_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,8.75 8000.00,8.75"/>
        <lane id=":5.4_0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,5.25 8000.00,5.25"/>
        <lane id=":5.4_0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,1.75 8000.00,1.75"/>
    </edge>
    <edge id=":5.4_3" function="internal">
        <lane id=":5.4_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,-8.75 8000.00,-8.75"/>
        <lane id=":5.4_3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,-5.25 8000.00,-5.25"/>
        <lane id=":5.4_3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="0.10" width="3.50" shape="8000.00,-1.75 8000.00,-1.75"/>
    </edge>
    <edge id=":5.end_0" function="internal">
        <lane id=":5.end_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="3.82" length="5.11" width="3.50" shape="10000.00,-1.75 10001.31,-0.88 10001.75,0.00 10001.31,0.88 10000.00,1.75"/>
    </edge>

    <edge id="-1" from="1.begin" to="2.1" priority="1" type="driving">
        <lane id="-1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="0.00,-8.75 2000.00,-8.75" type="driving"/>
        <lane id="-1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="0.00,-5.25 2000.00,-5.25" type="driving"/>
        <lane id="-1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="0.00,-1.75 2000.00,-1.75" type="driving"/>
    </edge>
    <edge id="-2" from="2.1" to="3.2" priority="1" type="driving">
        <lane id="-2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,-8.75 4000.00,-8.75" type="driving"/>
        <lane id="-2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,-5.25 4000.00,-5.25" type="driving"/>
        <lane id="-2_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,-1.75 4000.00,-1.75" type="driving"/>
    </edge>
    <edge id="-3" from="3.2" to="4.3" priority="1" type="driving">
        <lane id="-3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,-8.75 6000.00,-8.75" type="driving"/>
        <lane id="-3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,-5.25 6000.00,-5.25" type="driving"/>
        <lane id="-3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,-1.75 6000.00,-1.75" type="driving"/>
    </edge>
    <edge id="-4" from="4.3" to="5.4" priority="1" type="driving">
        <lane id="-4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,-8.75 8000.00,-8.75" type="driving"/>
        <lane id="-4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,-5.25 8000.00,-5.25" type="driving"/>
        <lane id="-4_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,-1.75 8000.00,-1.75" type="driving"/>
    </edge>
    <edge id="-5" from="5.4" to="5.end" priority="1" type="driving">
        <lane id="-5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,-8.75 10000.00,-8.75" type="driving"/>
        <lane id="-5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,-5.25 10000.00,-5.25" type="driving"/>
        <lane id="-5_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,-1.75 10000.00,-1.75" type="driving"/>
    </edge>
    <edge id="1" from="2.1" to="1.begin" priority="1" type="driving">
        <lane id="1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,8.75 0.00,8.75" type="driving"/>
        <lane id="1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,5.25 0.00,5.25" type="driving"/>
        <lane id="1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="2000.00,1.75 0.00,1.75" type="driving"/>
    </edge>
    <edge id="2" from="3.2" to="2.1" priority="1" type="driving">
        <lane id="2_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,8.75 2000.00,8.75" type="driving"/>
        <lane id="2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,5.25 2000.00,5.25" type="driving"/>
        <lane id="2_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="4000.00,1.75 2000.00,1.75" type="driving"/>
    </edge>
    <edge id="3" from="4.3" to="3.2" priority="1" type="driving">
        <lane id="3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,8.75 4000.00,8.75" type="driving"/>
        <lane id="3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,5.25 4000.00,5.25" type="driving"/>
        <lane id="3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="6000.00,1.75 4000.00,1.75" type="driving"/>
    </edge>
    <edge id="4" from="5.4" to="4.3" priority="1" type="driving">
        <lane id="4_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,8.75 6000.00,8.75" type="driving"/>
        <lane id="4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,5.25 6000.00,5.25" type="driving"/>
        <lane id="4_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="8000.00,1.75 6000.00,1.75" type="driving"/>
    </edge>
    <edge id="5" from="5.end" to="5.4" priority="1" type="driving">
        <lane id="5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="10000.00,8.75 8000.00,8.75" type="driving"/>
        <lane id="5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="10000.00,5.25 8000.00,5.25" type="driving"/>
        <lane id="5_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship" speed="33.33" length="2000.00" width="3.50" shape="10000.00,1.75 8000.00,1.75" type="driving"/>
    </edge>

    <junction id="1.begin" type="priority" x="0.00" y="0.00" incLanes="1_0 1_1 1_2" intLanes=":1.begin_0_0" shape="0.00,0.00 0.00,10.50 0.00,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="2.1" type="priority" x="2000.00" y="0.00" incLanes="2_0 2_1 2_2 -1_0 -1_1 -1_2" intLanes=":2.1_0_0 :2.1_0_1 :2.1_0_2 :2.1_3_0 :2.1_3_1 :2.1_3_2" shape="2000.00,10.50 2000.00,-10.50 2000.00,10.50">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="3.2" type="priority" x="4000.00" y="0.00" incLanes="3_0 3_1 3_2 -2_0 -2_1 -2_2" intLanes=":3.2_0_0 :3.2_0_1 :3.2_0_2 :3.2_3_0 :3.2_3_1 :3.2_3_2" shape="4000.00,10.50 4000.00,-10.50 4000.00,10.50">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="4.3" type="priority" x="6000.00" y="0.00" incLanes="4_0 4_1 4_2 -3_0 -3_1 -3_2" intLanes=":4.3_0_0 :4.3_0_1 :4.3_0_2 :4.3_3_0 :4.3_3_1 :4.3_3_2" shape="6000.00,10.50 6000.00,-10.50 6000.00,10.50">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="5.4" type="priority" x="8000.00" y="0.00" incLanes="5_0 5_1 5_2 -4_0 -4_1 -4_2" intLanes=":5.4_0_0 :5.4_0_1 :5.4_0_2 :5.4_3_0 :5.4_3_1 :5.4_3_2" shape="8000.00,10.50 8000.00,-10.50 8000.00,10.50">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="5.end" type="priority" x="10000.00" y="0.00" incLanes="-5_0 -5_1 -5_2" intLanes=":5.end_0_0" shape="10000.00,0.00 10000.00,-10.50 10000.00,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <connection from="-1" to="-2" fromLane="0" toLane="0" via=":2.1_3_0" dir="s" state="M"/>
    <connection from="-1" to="-2" fromLane="1" toLane="1" via=":2.1_3_1" dir="s" state="M"/>
    <connection from="-1" to="-2" fromLane="2" toLane="2" via=":2.1_3_2" dir="s" state="M"/>
    <connection from="-2" to="-3" fromLane="0" toLane="0" via=":3.2_3_0" dir="s" state="M"/>
    <connection from="-2" to="-3" fromLane="1" toLane="1" via=":3.2_3_1" dir="s" state="M"/>
    <connection from="-2" to="-3" fromLane="2" toLane="2" via=":3.2_3_2" dir="s" state="M"/>
    <connection from="-3" to="-4" fromLane="0" toLane="0" via=":4.3_3_0" dir="s" state="M"/>
    <connection from="-3" to="-4" fromLane="1" toLane="1" via=":4.3_3_1" dir="s" state="M"/>
    <connection from="-3" to="-4" fromLane="2" toLane="2" via=":4.3_3_2" dir="s" state="M"/>
    <connection from="-4" to="-5" fromLane="0" toLane="0" via=":5.4_3_0" dir="s" state="M"/>
    <connection from="-4" to="-5" fromLane="1" toLane="1" via=":5.4_3_1" dir="s" state="M"/>
    <connection from="-4" to="-5" fromLane="2" toLane="2" via=":5.4_3_2" dir="s" state="M"/>
    <connection from="-5" to="5" fromLane="2" toLane="2" via=":5.end_0_0" dir="t" state="M"/>
    <connection from="1" to="-1" fromLane="2" toLane="2" via=":1.begin_0_0" dir="t" state="M"/>
    <connection from="2" to="1" fromLane="0" toLane="0" via=":2.1_0_0" dir="s" state="M"/>
    <connection from="2" to="1" fromLane="1" toLane="1" via=":2.1_0_1" dir="s" state="M"/>
    <connection from="2" to="1" fromLane="2" toLane="2" via=":2.1_0_2" dir="s" state="M"/>
    <connection from="3" to="2" fromLane="0" toLane="0" via=":3.2_0_0" dir="s" state="M"/>
    <connection from="3" to="2" fromLane="1" toLane="1" via=":3.2_0_1" dir="s" state="M"/>
    <connection from="3" to="2" fromLane="2" toLane="2" via=":3.2_0_2" dir="s" state="M"/>
    <connection from="4" to="3" fromLane="0" toLane="0" via=":4.3_0_0" dir="s" state="M"/>
    <connection from="4" to="3" fromLane="1" toLane="1" via=":4.3_0_1" dir="s" state="M"/>
    <connection from="4" to="3" fromLane="2" toLane="2" via=":4.3_0_2" dir="s" state="M"/>
    <connection from="5" to="4" fromLane="0" toLane="0" via=":5.4_0_0" dir="s" state="M"/>
    <connection from="5" to="4" fromLane="1" toLane="1" via=":5.4_0_1" dir="s" state="M"/>
    <connection from="5" to="4" fromLane="2" toLane="2" via=":5.4_0_2" dir="s" state="M"/>

    <connection from=":1.begin_0" to="-1" fromLane="0" toLane="2" dir="t" state="M"/>
    <connection from=":2.1_0" to="1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2.1_0" to="1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2.1_0" to="1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":2.1_3" to="-2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2.1_3" to="-2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2.1_3" to="-2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":3.2_0" to="2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3.2_0" to="2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":3.2_0" to="2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":3.2_3" to="-3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3.2_3" to="-3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":3.2_3" to="-3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":4.3_0" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4.3_0" to="3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4.3_0" to="3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":4.3_3" to="-4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4.3_3" to="-4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4.3_3" to="-4" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":5.4_0" to="4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5.4_0" to="4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":5.4_0" to="4" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":5.4_3" to="-5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5.4_3" to="-5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":5.4_3" to="-5" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":5.end_0" to="5" fromLane="0" toLane="2" dir="t" state="M"/>

</net>
