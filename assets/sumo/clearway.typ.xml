<?xml version="1.0" encoding="UTF-8"?>
<!-- netconvert type map for Clearway's OpenDRIVE roads: SUMO's own OpenDRIVE map
     (data/typemap/opendriveNetconvert.typ.xml) with driving lanes at 120 km/h, the speed limit that
     Clearway's embedded traffic takes where a road names none (road/xodr.hpp reads no speed records),
     so that SUMO's drivers and Clearway's want the same speeds. Shoulders, borders and medians are
     dropped, as Clearway's traffic never drives on them. -->
<types>
  <type id="driving"    priority="1" speed="33.33" width="3.50" disallow="pedestrian rail rail_urban rail_electric rail_fast tram ship"/>
  <type id="entry"      priority="1" speed="22.22" width="3.50" disallow="pedestrian rail rail_urban rail_electric rail_fast tram ship"/>
  <type id="exit"       priority="1" speed="22.22" width="3.50" disallow="pedestrian rail rail_urban rail_electric rail_fast tram ship"/>
  <type id="onRamp"     priority="1" speed="22.22" width="3.50" disallow="pedestrian bicycle moped rail rail_urban rail_electric rail_fast tram ship"/>
  <type id="offRamp"    priority="1" speed="22.22" width="3.50" disallow="pedestrian bicycle moped rail rail_urban rail_electric rail_fast tram ship"/>
  <type id="none"       priority="0" speed="1.39"  width="1.0" disallow="all" discard="true"/>
  <type id="shoulder"   priority="0" speed="1.39"  width="1.0" disallow="all" discard="true"/>
  <type id="border"     priority="0" speed="1.39"  width="0.1" disallow="all" discard="true"/>
  <type id="median"     priority="0" speed="1.39"  width="0.1" disallow="all" discard="true"/>
  <type id="sidewalk"   priority="0" speed="1.39"  width="2.0" disallow="all" discard="true"/>
  <type id="restricted" priority="0" speed="13.89" width="3.50" disallow="all" discard="true"/>
  <type id="parking"    priority="0" speed="1.39"  width="2.50" disallow="all" discard="true"/>
</types>
