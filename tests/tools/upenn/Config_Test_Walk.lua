-- A walk configuration written for kick-designer's tests in the structure of the UPennalizers
-- DARwIn-OP walk configuration (Config.servo lookups, require('unix'), walk.walkKickDef with a
-- later definition replacing an earlier one); its figures are the authors' 2012 ones as
-- ../shared/upenn/authors_2012.toml lists them.
module(..., package.seeall); require('vector')
require 'unix'

walk = {};
walk.stanceLimitX = {-0.10, 0.10};
walk.velLimitX = {-.03, .08};
walk.bodyHeight = 0.295;
walk.bodyTilt = 20 * math.pi / 180;
walk.footX = -0.020;
walk.footY = 0.035;
walk.supportX = 0;
walk.qLArm = math.pi / 180 * vector.new({90, 2, -40});
walk.tStep = 0.25;
walk.tZmp = 0.165;
walk.stepHeight = 0.035;
walk.phSingle = {0.1, 0.9};

gyroFactor = 0.273 * math.pi / 180 * 300 / 1024;
if Config.servo.pid == 1 then
  walk.ankleImuParamX = {0.5, 0.3 * gyroFactor, 1 * math.pi / 180, 25 * math.pi / 180};
else
  walk.ankleImuParamX = {0.9, 0.3 * gyroFactor, 0, 25 * math.pi / 180};
end

-- tStep stepType supportLeg stepHeight supportMod shiftFactor footPos1 footPos2
walk.walkKickDef = {}
walk.walkKickDef["FrontLeft"] = {
  {0.30, 1, 0, 0.035, {0, 0}, 0.6, {0.06, 0, 0}},
  {0.40, 2, 1, 0.05, {0.02, -0.02}, 0.5, {0.12, 0, 0}, {0.09, 0, 0}},
  {walk.tStep, 1, 0, 0.035, {0, 0}, 0.5, {0.04, 0, 0}},
}
walk.walkKickDef["FrontRight"] = {
  {0.30, 1, 1, 0.035, {0, 0}, 0.4, {0.06, 0, 0}},
  {0.40, 2, 0, 0.05, {0.02, 0.02}, 0.5, {0.12, 0, 0}, {0.09, 0, 0}},
  {walk.tStep, 1, 1, 0.035, {0, 0}, 0.5, {0.04, 0, 0}},
}
-- a step back first: four steps
walk.walkKickDef["FrontLeft2"] = {
  {0.30, 1, 1, 0.035, {0, 0}, 0.4, {-0.06, 0, 0}},
  {0.30, 1, 0, 0.035, {0.02, 0}, 0.6, {0.06, 0, 0}},
  {0.40, 2, 1, 0.05, {0.0, -0.02}, 0.5, {0.12, 0, 0}, {0.09, 0, 0}},
  {walk.tStep, 1, 0, 0.035, {0, 0}, 0.5, {0.04, 0, 0}},
}
-- replaced below
walk.walkKickDef["SideLeft"] = {
  {0.30, 1, 1, 0.035, {0, 0}, 0.4, {0.04, 0.04, 0}},
  {0.35, 3, 0, 0.07, {-0.01, 0.01}, 0.5, {0.06, -0.05, 0}, {0.09, 0.005, 0}},
  {0.25, 1, 1, 0.035, {0, 0}, 0.5, {0, 0, 0}},
}
walk.walkKickDef["SideLeft"] = {
  {0.30, 1, 1, 0.035, {0, 0}, 0.4, {0.0, 0.04, 10 * math.pi / 180}},
  {0.35, 3, 0, 0.05, {0.01, 0.01}, 0.5,
    {0.06, -0.05, -20 * math.pi / 180}, {0.09, 0.005, 0}},
  {0.25, 1, 1, 0.035, {0.01, 0}, 0.5, {0, 0, 0}},
}
walk.walkKickDef["SideRight"] = {
  {0.30, 1, 0, 0.035, {0, 0}, 0.6, {0.0, -0.04, -10 * math.pi / 180}},
  {0.35, 3, 1, 0.05, {0.01, -0.01}, 0.5,
    {0.06, 0.05, 20 * math.pi / 180}, {0.09, -0.005, 0}},
  {0.25, 1, 0, 0.035, {0.01, 0}, 0.5, {0, 0, 0}},
}
walk.walkKickPh = 0.5;

walk.kickXComp = 0;
walk.supportCompL = {0, 0, 0};
walk.supportCompR = {0, 0, 0};

local robotName = unix.gethostname();
require('calibration');
if calibration.cal and calibration.cal[robotName] then
  walk.kickXComp = calibration.cal[robotName].kickXComp;
end
