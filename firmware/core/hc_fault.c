/* hc_fault.c: names of the fault codes in hc_fault.h. */
#include "hc_fault.h"

const char *hc_fault_name(int code)
{
    switch (code) {
    case HC_FAULT_NONE: return "NONE";
    case HC_FAULT_SENSOR_NONFINITE: return "SENSOR_NONFINITE";
    case HC_FAULT_Q_RANGE: return "Q_RANGE";
    case HC_FAULT_QD_RANGE: return "QD_RANGE";
    case HC_FAULT_F_RANGE: return "F_RANGE";
    case HC_FAULT_SENSOR_TIMEOUT: return "SENSOR_TIMEOUT";
    case HC_FAULT_SENSOR_COUNTER: return "SENSOR_COUNTER";
    case HC_FAULT_SINGULAR: return "SINGULAR";
    case HC_FAULT_OUTPUT_NONFINITE: return "OUTPUT_NONFINITE";
    case HC_FAULT_BUS_OFF: return "BUS_OFF";
    case HC_FAULT_OVERRUN: return "OVERRUN";
    case HC_FAULT_PLATFORM: return "PLATFORM";
    case HC_FAULT_F_RATE: return "F_RATE";
    case HC_FAULT_F_STUCK: return "F_STUCK";
    case HC_FAULT_CONTACT_LOST: return "CONTACT_LOST";
    default: return "UNKNOWN";
    }
}
