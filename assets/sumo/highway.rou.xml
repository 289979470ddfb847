<?xml version="1.0" encoding="UTF-8"?>
<!-- Traffic for highway.net.xml (netconvert of roads/highway.xodr with clearway.typ.xml) at the highway
     scene's density, 25 vehicles per km and lane (scenes/highway.json), in both directions:
       - at t = 0, 150 vehicles on each 2 km road of each direction (25 × 3 lanes × 2 km) at random
         free places and lanes, each at the highest speed that is safe behind its leader (departSpeed
         max): 24.3 per km and lane after 6 s. At their desired speed SUMO found room for too few
         (19.7 after 6 s, the rest dropped); from a standstill all of them enter (25.2), but the whole
         road then starts from rest;
       - then 7,200 veh/h entering each end (about SUMO's insertion capacity for 3 lanes at these
         speeds), free lane, full speed; vehicles that cannot enter within 5 s are dropped
         (highway.sumocfg, max-depart-delay), so no queue builds at the entry.
     Measured with SUMO 1.15 (seed 1) over minutes 5 to 30: 24.1 vehicles per km and lane (the
     vehicles in the network over its 60 lane-km), a little below the scene's 25. The entries run at
     SUMO's insertion capacity (with the earlier fill, 7,800 and 8,400 veh/h gave 22.9 and 23.2, no
     more than 7,200's 23.7), and 25 per km and lane at 110-120 km/h is about 2,900 veh/h per lane,
     more than SUMO's default drivers (tau 1 s) carry.
     The mix follows the scene: 20 % vans (vClass delivery, drawn as vans) and 12 % trucks. -->
<routes>
  <vTypeDistribution id="mix">
    <vType id="car" vClass="passenger" length="4.6" maxSpeed="36.1" speedFactor="normc(1,0.1,0.7,1.2)" probability="0.68"/>
    <vType id="van" vClass="delivery" length="5.3" maxSpeed="27.8" speedFactor="normc(1,0.08,0.7,1.2)" probability="0.20"/>
    <vType id="truck" vClass="truck" length="9.5" maxSpeed="23.6" speedFactor="normc(1,0.03,0.9,1.05)" probability="0.12"/>
  </vTypeDistribution>
  <route id="east_1" edges="-1 -2 -3 -4 -5"/>
  <route id="west_1" edges="5 4 3 2 1"/>
  <route id="east_2" edges="-2 -3 -4 -5"/>
  <route id="west_2" edges="4 3 2 1"/>
  <route id="east_3" edges="-3 -4 -5"/>
  <route id="west_3" edges="3 2 1"/>
  <route id="east_4" edges="-4 -5"/>
  <route id="west_4" edges="2 1"/>
  <route id="east_5" edges="-5"/>
  <route id="west_5" edges="1"/>
  <flow id="east_fill_1" route="east_1" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="west_fill_1" route="west_1" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="east_fill_2" route="east_2" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="west_fill_2" route="west_2" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="east_fill_3" route="east_3" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="west_fill_3" route="west_3" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="east_fill_4" route="east_4" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="west_fill_4" route="west_4" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="east_fill_5" route="east_5" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="west_fill_5" route="west_5" type="mix" begin="0" end="0.1" number="150" departPos="random_free" departLane="random" departSpeed="max"/>
  <flow id="east" route="east_1" type="mix" begin="0.1" end="86400" vehsPerHour="7200" departLane="free" departSpeed="max"/>
  <flow id="west" route="west_1" type="mix" begin="0.1" end="86400" vehsPerHour="7200" departLane="free" departSpeed="max"/>
</routes>
